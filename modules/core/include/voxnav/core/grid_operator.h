#pragma once
/// \file grid_operator.h
/// \brief GridOperator: the Operator (operator.h) whose input is a voxel grid, given as a model
///        or as hard voxels given as points.

#include <memory>

#include <voxnav/core/operator.h>
#include <voxnav/core/point_set.h>
#include <voxnav/core/voxel_class.h>

namespace voxnav {

/// The base of the operators on one voxel grid (NavigableSpace, ConnectedComponents).
class GridOperator : public Operator {
 public:
  using GridConstPtr = std::shared_ptr<const VoxelModel>;
  using PointSetConstPtr = std::shared_ptr<const PointSet>;

  /// The model to operate on (shared), with the meaning of its values.
  void setInputGrid(GridConstPtr grid, ClassScheme scheme = ClassScheme::Model);
  /// The model to operate on, borrowed: the caller keeps it alive until compute() returns.
  void setInputGrid(const VoxelModel& grid, ClassScheme scheme = ClassScheme::Model);
  void setInputGrid(const VoxelModel&& grid, ClassScheme scheme = ClassScheme::Model) = delete;
  /// Hard voxels given as points (m), shared: at compute() they are voxelized at `voxelSize` (m,
  /// > 0) into a model whose bounds hold every point with one voxel of air around
  /// (boundingGeometry()).
  void setInputCloud(PointSetConstPtr points, double voxelSize);
  /// The same, borrowed: the caller keeps the points alive until compute() returns.
  void setInputCloud(const PointSet& points, double voxelSize);
  void setInputCloud(const PointSet&& points, double voxelSize) = delete;

  /// The scheme of the input (a cloud input is ClassScheme::Model).
  [[nodiscard]] ClassScheme classScheme() const { return scheme_; }

 protected:
  /// Checks the input: std::logic_error("<Class>: no input grid; call setInputGrid() or
  /// setInputCloud() first") without one or for an empty grid or cloud, std::invalid_argument
  /// naming the parameter 'voxelSize' for a cloud's voxel size <= 0. Part of each validate().
  void validateInput() const;
  /// The voxel size (m) of the input: the grid's, or the cloud's voxelization. After validateInput().
  [[nodiscard]] double inputVoxelSize() const;
  /// The grid to compute on: the input grid, or the cloud voxelized now. After validateInput().
  [[nodiscard]] const VoxelModel& resolveInput();

 private:
  InputPtr<VoxelModel> grid_;
  InputPtr<PointSet> cloud_;
  double cloudVoxelSize_ = 0.0;
  GridConstPtr voxelized_;  ///< the cloud's grid, made by the last resolveInput()
  ClassScheme scheme_ = ClassScheme::Model;
};

}  // namespace voxnav
