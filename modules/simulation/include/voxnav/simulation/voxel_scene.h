#pragma once
/// \file voxel_scene.h
/// \brief A voxel model as a ray scene: a beam stops at the first blocking voxel it enters,
///        exactly, as the paper's simulation does (hard voxels; hard or unknown in carved models).
///        The distance is where the beam enters that voxel's cell.
///
/// Exact semantics (what "the first blocking voxel" means, to the last bit). For a ray with
/// origin o and unit direction d (floats, world frame, m) in a grid with corner g and voxel
/// size s:
///  - o'_a = (o_a - g_a) / s and m_a = s / d_a are evaluated in double and rounded to float;
///  - the ray crosses lattice plane k of axis a (the plane between voxels k-1 and k) at
///    t_a(k) = (float(k) - o'_a) * m_a, in float; an axis with d_a == 0 (or |m_a| infinite) is
///    never crossed, and its voxel index is floor(o'_a);
///  - the ray walks the cells in the order of these crossings (Amanatides and Woo, 1987); at
///    equal crossing times x comes before y before z, so every step changes one index by one
///    and the walk is 6-connected;
///  - at time t the ray is in the cell reached after every crossing with t_a(k) <= t;
///  - the hit is the first cell of the walk that is blocking, inside the grid, left after tNear
///    (its exit time > tNear) and entered no later than tFar (entry time <= tFar); the distance
///    is max(entry time, tNear). So a ray that starts (at tNear) inside a blocking voxel hits at
///    tNear. Outside the grid everything is empty: a ray may start outside and enter the grid.
/// A ray whose direction is zero or not finite hits nothing.
/// The normal is that of the voxel face the walk entered the cell through (axis-aligned, facing
/// the ray's origin); when the ray's origin itself lies in the hit cell, it is -d.
///
/// How it is fast: a chessboard (L-infinity) distance transform of the empty space, one byte per
/// voxel, tells how many voxels around a cell are certainly empty; the walk jumps out of that
/// cube in one step and then restores the exact per-axis state of the walk from the crossing
/// times, so the result is the one a plain cell-by-cell walk gives (voxel_scene.cpp).

#include <cstdint>
#include <limits>
#include <memory>

#include <Eigen/Core>

#include <voxnav/core/voxel_class.h>
#include <voxnav/simulation/ray_scene.h>

namespace voxnav {

/// One ray's result in a voxel scene.
struct VoxelHit {
  bool hit = false;
  float distance = std::numeric_limits<float>::infinity();  ///< m along the unit direction; +inf without hit
  Eigen::Vector3i voxel{-1, -1, -1};                        ///< the hit voxel (indices), (-1,-1,-1) without hit
  Eigen::Vector3f normal{0, 0, 0};                          ///< unit, facing the origin; 0 without hit
};

class VoxelScene : public RayScene {
 public:
  /// \param[in] model  the grid (kept by shared pointer; must not change while the scene lives);
  /// \param[in] scheme its classes; in a carved model unknown voxels stop beams too unless
  ///                   `unknownBlocks` is false. Hard voxels always block.
  /// Builds the distance transform: O(voxels) time, one byte per voxel. Throws
  /// std::invalid_argument for a null or empty model.
  VoxelScene(std::shared_ptr<const VoxelModel> model, ClassScheme scheme, bool unknownBlocks = true);
  ~VoxelScene() override;
  VoxelScene(const VoxelScene&) = delete;
  VoxelScene& operator=(const VoxelScene&) = delete;

  void intersect(const RayBatch& rays, RayHits& hits, bool wantNormals, int threads) const override;
  [[nodiscard]] Eigen::AlignedBox3f bounds() const override;
  [[nodiscard]] const char* className() const override { return "VoxelScene"; }

  /// One ray, with the hit voxel. Same semantics (and the same code) as intersect().
  /// \param[in] origin, direction world frame (m), direction of unit length
  /// \param[in] tNear, tFar the segment of the ray that counts (m), 0 <= tNear <= tFar
  [[nodiscard]] VoxelHit castRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tNear,
                                 float tFar) const;

  [[nodiscard]] const VoxelModel& model() const;
  /// The chessboard distance (voxels) of voxel (x, y, z) to the nearest blocking voxel, 0 for a
  /// blocking voxel, saturated at 255; outside the grid counts as empty. Exposed for tests.
  /// Throws std::out_of_range for a voxel outside the grid.
  [[nodiscard]] std::uint8_t emptyRadius(int x, int y, int z) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxnav
