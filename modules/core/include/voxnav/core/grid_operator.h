#pragma once
/// \file grid_operator.h
/// \brief The base of every voxnav operator: PCL's lifecycle (set inputs, set parameters,
///        compute(output)), with validation in one place before any work starts.
///
/// \code
///   voxnav::NavigableSpace nav;     // parameters have sensible defaults
///   nav.setInputGrid(model);        // or setInputCloud(points, voxelSize)
///   nav.setActor(Actor::pedestrian());
///   NavigableSpaceResult result;
///   nav.compute(result);            // validates, then runs; throws naming the class on misuse
/// \endcode

#include <memory>
#include <stdexcept>
#include <string>

#include <voxnav/core/point_set.h>
#include <voxnav/core/voxel_class.h>

namespace voxnav {

class GridOperator {
 public:
  using GridConstPtr = std::shared_ptr<const VoxelModel>;

  virtual ~GridOperator() = default;

  /// The model to operate on, with the meaning of its values.
  void setInputGrid(GridConstPtr grid, ClassScheme scheme = ClassScheme::Model) {
    grid_ = std::move(grid);
    scheme_ = scheme;
  }
  /// Hard voxels given as points (m): they are voxelized at `voxelSize` into a model whose
  /// bounds hold every point with one voxel of air around (boundingGeometry()).
  void setInputCloud(const PointSet& points, double voxelSize) {
    if (!(voxelSize > 0.0)) fail("setInputCloud: voxel size must be > 0");
    grid_ = std::make_shared<VoxelModel>(voxelizePoints(points, boundingGeometry(points, voxelSize, 1)));
    scheme_ = ClassScheme::Model;
  }

  [[nodiscard]] const GridConstPtr& inputGrid() const { return grid_; }
  [[nodiscard]] ClassScheme classScheme() const { return scheme_; }

  /// The class name used in error messages ("NavigableSpace").
  [[nodiscard]] virtual const char* className() const = 0;

 protected:
  /// Throws std::logic_error("<Class>: no input grid; call setInputGrid() or setInputCloud() first").
  void requireInput() const {
    if (!grid_) fail("no input grid; call setInputGrid() or setInputCloud() first");
    if (grid_->empty()) fail("the input grid is empty");
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw std::logic_error(std::string(className()) + ": " + message);
  }
  [[noreturn]] void badParameter(const std::string& message) const {
    throw std::invalid_argument(std::string(className()) + ": " + message);
  }

 private:
  GridConstPtr grid_;
  ClassScheme scheme_ = ClassScheme::Model;
};

}  // namespace voxnav
