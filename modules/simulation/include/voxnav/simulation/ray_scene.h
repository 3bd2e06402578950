#pragma once
/// \file ray_scene.h
/// \brief What a laser beam can hit: one interface for mesh scenes (Embree) and voxel scenes.

#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace voxnav {

/// A batch of rays from one origin (a scanner station): all rays share the origin.
struct RayBatch {
  Eigen::Vector3f origin{0, 0, 0};
  const Eigen::Vector3f* directions = nullptr;  ///< unit vectors, world frame
  std::size_t count = 0;
  float tNear = 0.0f;  ///< ignore hits nearer than this (m)
  float tFar = std::numeric_limits<float>::infinity();
};

/// Per ray: the distance to the first surface (m), or +inf when the ray hits nothing within
/// [tNear, tFar]; optionally the unit surface normal there (facing the ray's origin).
struct RayHits {
  std::vector<float> distance;
  std::vector<Eigen::Vector3f> normal;  ///< filled only when requested
};

class RayScene {
 public:
  using ConstPtr = std::shared_ptr<const RayScene>;
  virtual ~RayScene() = default;
  /// Casts the batch on `threads` threads (0: all cores; 1: the calling thread only). Results
  /// are identical for any thread count. `hits.distance` (and `hits.normal` when wantNormals,
  /// else it is cleared) is resized to rays.count. Throws std::invalid_argument naming the class
  /// for a batch without directions, tNear < 0 or NaN, tFar NaN, or a non-finite origin.
  /// Implementations are const and safe to call from several threads at once (the simulator
  /// casts blocks of beams concurrently with threads = 1 each).
  virtual void intersect(const RayBatch& rays, RayHits& hits, bool wantNormals, int threads) const = 0;
  /// World bounding box of the scene (m).
  [[nodiscard]] virtual Eigen::AlignedBox3f bounds() const = 0;
  [[nodiscard]] virtual const char* className() const = 0;
};

}  // namespace voxnav
