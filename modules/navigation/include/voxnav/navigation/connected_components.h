#pragma once
/// \file connected_components.h
/// \brief Connected components of voxel sets: dense masks (labelComponents) and vertical runs
///        (labelRunComponents, what NavigableSpace uses).
///
/// Labels are 1..K in order of decreasing size; equal sizes are ordered by their first voxel
/// (smallest linear index, x fastest), so labels are stable: the same set always gets the same
/// labels. 0 means "not in the set".

#include <cstdint>
#include <memory>
#include <vector>

#include <voxnav/core/column_runs.h>
#include <voxnav/core/dense_grid.h>
#include <voxnav/core/grid_operator.h>

namespace voxnav {

/// Which neighbours touch: 6 share a face, 18 a face or an edge, 26 a face, an edge or a corner.
enum class Connectivity { Face6 = 6, Edge18 = 18, Vertex26 = 26 };

/// \param[in]  mask   the set: voxels != 0.
/// \param[in]  conn   the neighbourhood.
/// \param[out] labels 0 outside the set, 1..K inside (resized to the mask's geometry).
/// \return the size (voxel count) of component k at index k-1; sizes are non-increasing.
/// Cost: O(voxels) time (union-find over the mask, path halving), 4 bytes per grid voxel for the labels.
std::vector<std::size_t> labelComponents(const DenseGrid<std::uint8_t>& mask, Connectivity conn,
                                         DenseGrid<std::uint32_t>& labels);

/// Components of the runs of `set`: runs are connected when they share a face (Face6: horizontally
/// neighbouring columns whose z ranges overlap, or touching runs of one column), an edge or a corner.
/// \param[out] runLabel label (1..K) of each run of set.runs(); the same labels labelComponents()
///                      gives the voxels of the set (same order: size, then first voxel).
/// \return the voxel count of component k at index k-1, non-increasing.
/// Cost: O(runs) time and memory, independent of the grid's volume.
std::vector<std::size_t> labelRunComponents(const ColumnRuns& set, Connectivity conn, std::vector<std::uint32_t>& runLabel);

/// The operator form (core/operator.h): a mask grid in (voxels != 0), labels out.
class ConnectedComponents : public GridOperator {
 public:
  using Ptr = std::shared_ptr<ConnectedComponents>;
  using ConstPtr = std::shared_ptr<const ConnectedComponents>;

  void setConnectivity(Connectivity c) { conn_ = c; }
  /// Checks the input and the parameter 'connectivity' (6, 18 or 26); compute() calls it.
  void validate() const;
  /// Validates, then labels (labelComponents()).
  /// \param[out] labels the labels (overwritten); sizes() has the component sizes afterwards.
  void compute(DenseGrid<std::uint32_t>& labels);
  [[nodiscard]] const std::vector<std::size_t>& sizes() const { return sizes_; }
  [[nodiscard]] const char* className() const override { return "ConnectedComponents"; }

 private:
  Connectivity conn_ = Connectivity::Vertex26;
  std::vector<std::size_t> sizes_;
};

}  // namespace voxnav
