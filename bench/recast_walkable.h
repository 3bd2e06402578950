#pragma once
/// \file recast_walkable.h
/// \brief Benchmark-only: Recast's walkable spans of a triangle mesh, the peer of NavigableSpace.
///
/// Runs the first half of Recast's navmesh pipeline (the part that corresponds to the paper's
/// navigable floor): create a heightfield over the grid's bounds, mark triangles walkable by
/// slope, rasterize them into solid spans, the three span filters (low hanging obstacles, ledges,
/// low height), build the compact heightfield (open space) and erode the walkable area by the
/// agent radius. Regions, contours and polygons are not built: they add nothing to "which floor
/// is walkable".
///
/// Frames: voxnav is z up, Recast is y up. setInputMesh() maps (x, y, z) -> (x, z, y) and, since
/// that swap mirrors space, reverses the winding of every triangle so that upward faces keep an
/// upward normal (rcMarkWalkableTriangles tests the normal). Recast cell (x, z) is voxnav column
/// (x, y); span heights are in cells of `cellHeight` above the bounds' minimum z.
///
/// Recast is a pimpl here (style.md): this header does not include Recast.h.

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include <voxnav/core/grid_geometry.h>
#include <voxnav/core/triangle_mesh.h>

namespace voxnav::bench {

/// Recast's parameters: sizes in metres, the agent in cells (Recast's own units).
struct RecastWalkableParams {
  float cellSize = 0.05f;            ///< cs: horizontal cell size (m)
  float cellHeight = 0.05f;          ///< ch: vertical cell size (m)
  float walkableSlopeAngle = 45.0f;  ///< degrees
  int walkableHeight = 36;           ///< cells of headroom (a span needs more than this much)
  int walkableClimb = 5;             ///< cells: highest step; also rcRasterizeTriangles' flagMergeThr
  int walkableRadius = 4;            ///< cells: rcErodeWalkableArea's radius
};

/// One walkable span after erosion: its column (voxnav x, y) and floor height in cells.
struct RecastSpan {
  int x = 0, y = 0;
  int floorCell = 0;  ///< top of the solid span below the open span, in cells above the bounds' minimum z
};

struct RecastWalkableResult {
  GridGeometry bounds;  ///< the heightfield's box (as set by setInputMesh)
  float cellSize = 0.0f, cellHeight = 0.0f;
  std::size_t triangles = 0;
  std::size_t walkableTriangles = 0;  ///< triangles rcMarkWalkableTriangles marked walkable
  /// Spans of the compact heightfield: the walkable solid spans after the filters, before erosion.
  std::size_t openSpans = 0;
  std::size_t walkableSpans = 0;     ///< compact spans with area != RC_NULL_AREA after erosion
  std::vector<RecastSpan> walkable;  ///< the walkable spans, columns in raster order (x fastest)

  /// World height (m) of the floor of a span at `floorCell`.
  [[nodiscard]] double floorZ(int floorCell) const {
    return bounds.origin.z() + static_cast<double>(floorCell) * static_cast<double>(cellHeight);
  }
  /// Area (m^2) of the walkable spans whose floor lies in [z0, z1) m.
  [[nodiscard]] double areaBetween(double z0, double z1) const;
  /// Area (m^2) of all walkable spans.
  [[nodiscard]] double area() const {
    return static_cast<double>(walkableSpans) * static_cast<double>(cellSize) * static_cast<double>(cellSize);
  }
};

/// The operator: set the mesh and its bounds, set parameters, compute(result).
class RecastWalkable {
 public:
  RecastWalkable();
  ~RecastWalkable();
  RecastWalkable(const RecastWalkable&) = delete;
  RecastWalkable& operator=(const RecastWalkable&) = delete;

  /// Copies `mesh` (z up, metres) into Recast's y-up vertex and index arrays. The heightfield
  /// covers `bounds` (the grid's box): width = nx cells, depth = ny cells. Cost O(mesh).
  void setInputMesh(const TriangleMesh& mesh, const GridGeometry& bounds);
  void setParameters(const RecastWalkableParams& params) { params_ = params; }
  [[nodiscard]] const RecastWalkableParams& parameters() const { return params_; }
  /// When false, compute() only counts the walkable spans (result.walkable stays empty).
  void setCollectSpans(bool collect) { collect_ = collect; }

  /// Heightfield, mark, rasterize, filters, compact heightfield, erosion; then the count.
  /// Throws std::logic_error("RecastWalkable: ...") without a mesh and std::runtime_error when
  /// a Recast step fails (out of memory).
  void compute(RecastWalkableResult& result);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RecastWalkableParams params_;
  bool collect_ = true;
};

}  // namespace voxnav::bench
