/// \file grid_operator.cpp
/// \brief GridOperator's inputs: a grid (shared or borrowed) or points voxelized at compute time.

#include <voxnav/core/grid_operator.h>

#include <cmath>

namespace voxnav {

void GridOperator::setInputGrid(GridConstPtr grid, ClassScheme scheme) {
  grid_.share(std::move(grid));
  cloud_.reset();
  voxelized_.reset();
  scheme_ = scheme;
}

void GridOperator::setInputGrid(const VoxelModel& grid, ClassScheme scheme) {
  grid_.borrow(grid);
  cloud_.reset();
  voxelized_.reset();
  scheme_ = scheme;
}

void GridOperator::setInputCloud(PointSetConstPtr points, double voxelSize) {
  cloud_.share(std::move(points));
  grid_.reset();
  voxelized_.reset();
  cloudVoxelSize_ = voxelSize;
  scheme_ = ClassScheme::Model;
}

void GridOperator::setInputCloud(const PointSet& points, double voxelSize) {
  cloud_.borrow(points);
  grid_.reset();
  voxelized_.reset();
  cloudVoxelSize_ = voxelSize;
  scheme_ = ClassScheme::Model;
}

void GridOperator::validateInput() const {
  if (cloud_) {
    if (!(cloudVoxelSize_ > 0.0) || !std::isfinite(cloudVoxelSize_)) {
      badParameter("voxelSize", "(of setInputCloud) must be > 0 m, got " + number(cloudVoxelSize_));
    }
    if (cloud_->empty()) fail("the input cloud is empty");
    return;
  }
  if (!grid_) fail("no input grid; call setInputGrid() or setInputCloud() first");
  if (grid_->empty()) fail("the input grid is empty");
}

double GridOperator::inputVoxelSize() const { return cloud_ ? cloudVoxelSize_ : grid_->geometry().voxelSize; }

const VoxelModel& GridOperator::resolveInput() {
  if (!cloud_) return *grid_;
  voxelized_ = std::make_shared<const VoxelModel>(voxelizePoints(*cloud_, boundingGeometry(*cloud_, cloudVoxelSize_, 1)));
  return *voxelized_;
}

}  // namespace voxnav
