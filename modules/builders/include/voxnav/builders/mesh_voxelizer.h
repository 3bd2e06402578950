#pragma once
/// \file mesh_voxelizer.h
/// \brief Models from triangle meshes: every voxel a triangle overlaps is hard (exact
///        triangle/box overlap), and optionally every voxel inside a closed volume.
///
/// \code
///   voxnav::TriangleMesh mesh = voxnav::io::readMesh("house.obj");
///   voxnav::MeshVoxelizer voxelizer;
///   voxelizer.setInputMesh(mesh);
///   voxelizer.setVoxelSize(0.05);
///   voxnav::VoxelModel model;
///   voxelizer.compute(model);          // 0 air, 1 hard; the grid holds the mesh with a voxel of air around
/// \endcode
///
/// **Surface.** A voxel is hard when its closed box and a triangle share a point, decided by the
/// separating axis theorem (Akenine-Möller's 13 axes). Hence no leaks: a face-adjacent path of
/// voxels from one side of a closed surface to the other is a connected union of closed boxes,
/// so one of its boxes meets the surface and is hard. Touching is the tie: a face that lies on a
/// voxel boundary would mark the voxels on both sides, and an edge or vertex on one the voxels
/// beside it. So each box is shrunk by a ten-thousandth of a voxel (kTieShift) on every side, and
/// a triangle that lies in a plane of constant x, y or z moves twice that along the axis, against
/// its normal. A voxel is then hard when a triangle meets it with positive area (to within
/// 1e-4 voxel), and a face on a voxel boundary marks only the voxel on its solid's side: a box
/// whose faces lie on voxel boundaries gives exactly the voxels between them, as a box script's
/// box does. (The no-leak argument needs positive-area crossings, which a surface that crosses
/// from one side to the other has, unless it runs within 1e-4 voxel along a voxel edge.)
///
/// **Filling** (MeshFill::Closed, the default). A voxel whose centre is inside the mesh is hard
/// too: inside means a positive winding number, counted along the vertical line through the
/// voxel centre (each triangle crossed adds the sign of its normal's z), over the parts of the
/// mesh that are closed along that line. The parts are the caller's (MeshVoxelizeOptions::parts:
/// one per IFC element, say) or else the sets of triangles joined by shared vertex positions; a
/// part is closed along a line when its crossings there sum to zero. So an open surface (a
/// covering, a chair modelled as faces) does not spoil the filling of the solids it overlaps in
/// plan, and a cavity (an inward shell inside an outward one) stays air. A solid with outward
/// normals (a wall, a slab, an IFC element) is filled; a room's cavity (winding 0) and a
/// surface with inward normals (a room modelled from inside) are not; overlapping solids are
/// filled once. The crossings are found by rasterising the triangles' plan projections on a
/// fixed-point lattice with a top-left rule, so a line through a shared edge or vertex is
/// counted once. MeshVoxelizerStats::unclosedColumns counts the (column, part) pairs left out.
///
/// **Parallel and deterministic.** Triangles are bucketed by z slabs of the grid (surface) and
/// by y rows (filling); each thread owns whole slabs or rows, so the model is the same bytes for
/// any thread count.
///
/// The cost is in the essay at the top of mesh_voxelizer.cpp.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <voxnav/core/grid_geometry.h>
#include <voxnav/core/operator.h>
#include <voxnav/core/triangle_mesh.h>
#include <voxnav/core/voxel_class.h>

namespace voxnav {

/// Whether closed volumes are filled (file header).
enum class MeshFill {
  None,    ///< only the voxels the triangles overlap
  Closed,  ///< also the voxels whose centre has a positive winding number
};

/// The tie-break: the voxel boxes' shrink, in voxels (an axis-aligned triangle moves twice that; file header).
inline constexpr double kTieShift = 1e-4;

struct MeshVoxelizeOptions {
  MeshFill fill = MeshFill::Closed;
  int threads = 0;  ///< 0: every hardware thread
  /// The closed part of each triangle (empty: triangles joined by shared vertex positions).
  std::vector<std::uint32_t> parts;
};

/// What one voxelization did.
struct MeshVoxelizerStats {
  std::size_t triangles = 0;            ///< triangles of the input
  std::size_t degenerateTriangles = 0;  ///< of zero area (skipped)
  std::size_t outsideTriangles = 0;     ///< entirely outside the grid
  std::size_t overlapTests = 0;  ///< triangle/voxel separating-axis tests run (cells the triangle only partly covers)
  std::size_t overlaps = 0;      ///< triangle/voxel overlaps found (a voxel may count several times)
  std::size_t surfaceVoxels = 0;        ///< distinct voxels hard from the surface
  std::size_t filledVoxels = 0;         ///< voxels hard from filling only
  std::size_t unclosedColumns = 0;      ///< (column, part) pairs left unfilled: their crossings do not balance
  double secondsSurface = 0.0, secondsFill = 0.0;
};

/// The grid for a mesh: its bounds (m) with `padding` voxels of air on every side, the origin a
/// multiple of `voxelSize` so that models of one building at one voxel size line up. Throws
/// std::invalid_argument for an empty mesh, a non-finite vertex or a voxel size <= 0.
[[nodiscard]] GridGeometry meshGridGeometry(const TriangleMesh& mesh, double voxelSize, int padding = 1);

/// True when the closed box [lo + shrink, lo + 1 - shrink]^3 (voxel units) and the triangle
/// (a, b, c) in the same units share a point (separating axis theorem). Exposed for tests.
[[nodiscard]] bool triangleOverlapsBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c, double shrink = 0.0);

/// Voxelizes `mesh` into a model of `geometry` (0 air, 1 hard; triangles outside are clipped).
[[nodiscard]] VoxelModel voxelizeMesh(const TriangleMesh& mesh, const GridGeometry& geometry,
                                      const MeshVoxelizeOptions& options = {}, MeshVoxelizerStats* stats = nullptr);

/// The operator form (core/operator.h): set a mesh and a voxel size (or a grid), compute the model.
class MeshVoxelizer : public Operator {
 public:
  using Ptr = std::shared_ptr<MeshVoxelizer>;
  using ConstPtr = std::shared_ptr<const MeshVoxelizer>;

  void setInputMesh(std::shared_ptr<const TriangleMesh> mesh) { mesh_.share(std::move(mesh)); }
  /// Borrowed: the caller keeps the mesh alive until compute() returns.
  void setInputMesh(const TriangleMesh& mesh) { mesh_.borrow(mesh); }
  void setInputMesh(const TriangleMesh&& mesh) = delete;
  /// Edge of the voxels (m, > 0); the grid is meshGridGeometry(mesh, size, padding).
  void setVoxelSize(double metres) { voxelSize_ = metres; }
  /// Voxels of air around the mesh's bounds (>= 0, default 1).
  void setPadding(int voxels) { padding_ = voxels; }
  /// A given grid instead (its voxel size wins over setVoxelSize); parts of the mesh outside it are clipped.
  void setGeometry(const GridGeometry& geometry) { geometry_ = geometry; }
  void setFill(MeshFill fill) { options_.fill = fill; }
  void setThreads(int threads) { options_.threads = threads; }
  /// The closed part of each triangle (MeshVoxelizeOptions::parts); empty: by shared vertices.
  void setTriangleParts(std::vector<std::uint32_t> parts) { options_.parts = std::move(parts); }

  /// std::logic_error without a mesh; std::invalid_argument naming 'voxelSize', 'padding',
  /// 'threads' or 'geometry', or for an empty mesh.
  void validate() const;
  /// Validates and voxelizes; `model` is overwritten. MemoryLimitError when the grid would not fit.
  void compute(VoxelModel& model);
  [[nodiscard]] const MeshVoxelizerStats& stats() const { return stats_; }
  [[nodiscard]] const char* className() const override { return "MeshVoxelizer"; }

 private:
  InputPtr<TriangleMesh> mesh_;
  double voxelSize_ = 0.0;
  int padding_ = 1;
  std::optional<GridGeometry> geometry_;
  MeshVoxelizeOptions options_;
  MeshVoxelizerStats stats_;
};

}  // namespace voxnav
