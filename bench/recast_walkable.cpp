/// \file recast_walkable.cpp
/// \brief Recast's walkable spans of a triangle mesh (benchmark-only peer of NavigableSpace).
///
/// What: the spans of a Recast compact heightfield that remain walkable after the standard
/// filters and the erosion by the agent radius: Recast's answer to "where can the agent stand".
///
/// How (Recast 1.5.1, as in its RecastDemo's Sample_SoloMesh up to rcErodeWalkableArea):
///   rcCreateHeightfield over the bounds; rcMarkWalkableTriangles (normal within the slope of
///   +y); rcRasterizeTriangles (each triangle clipped to every cell it touches, one solid span
///   per cell from floor(ymin) to ceil(ymax), merged with the spans it touches; the walkable flag
///   of the merged span is kept when the tops are within flagMergeThr); the filters
///   rcFilterLowHangingWalkableObstacles (a non-walkable span within climb above a walkable one
///   becomes walkable), rcFilterLedgeSpans (a walkable span next to a drop of more than climb, or
///   whose reachable neighbours differ by more than climb, is not walkable; cells on the
///   heightfield's border count as next to a drop), rcFilterWalkableLowHeightSpans (headroom
///   must exceed walkableHeight); rcBuildCompactHeightfield (open spans above the walkable solid
///   spans, 4-neighbour links where headroom and climb allow); rcErodeWalkableArea (a chamfer
///   distance transform, 2 per straight and 3 per diagonal step, from every span that lacks a
///   walkable linked neighbour; spans closer than 2 * radius are cleared).
///
/// Cost: rasterization O(triangles * cells touched), the filters O(spans * 4 neighbours' spans),
/// the compact build and the erosion O(spans). Memory: the solid spans (16 bytes each in pools)
/// plus 8 + 1 + 2 bytes per open span, and the copied mesh.
///
/// Reference: Mikko Mononen, Recast Navigation (github.com/recastnavigation/recastnavigation).

#include "recast_walkable.h"

#include <Recast.h>

#include <stdexcept>
#include <string>

namespace voxnav::bench {

struct RecastWalkable::Impl {
  std::vector<float> vertices;  // Recast frame: (x, z_voxnav, y_voxnav) per vertex
  std::vector<int> triangles;   // three vertex indices per triangle, winding reversed
  GridGeometry bounds;
  bool haveMesh = false;
};

RecastWalkable::RecastWalkable() : impl_(std::make_unique<Impl>()) {}
RecastWalkable::~RecastWalkable() = default;

void RecastWalkable::setInputMesh(const TriangleMesh& mesh, const GridGeometry& bounds) {
  bounds.validate("RecastWalkable");
  Impl& m = *impl_;
  m.vertices.resize(mesh.vertices.size() * 3);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& v = mesh.vertices[i];
    m.vertices[3 * i + 0] = v.x();
    m.vertices[3 * i + 1] = v.z();
    m.vertices[3 * i + 2] = v.y();
  }
  m.triangles.resize(mesh.triangles.size() * 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    m.triangles[3 * t + 0] = tri[0];  // (0, 2, 1): the axis swap mirrors, so reverse the winding
    m.triangles[3 * t + 1] = tri[2];
    m.triangles[3 * t + 2] = tri[1];
  }
  m.bounds = bounds;
  m.haveMesh = true;
}

double RecastWalkableResult::areaBetween(double z0, double z1) const {
  std::size_t n = 0;
  for (const RecastSpan& s : walkable) {
    const double z = floorZ(s.floorCell);
    if (z >= z0 && z < z1) ++n;
  }
  return static_cast<double>(n) * static_cast<double>(cellSize) * static_cast<double>(cellSize);
}

void RecastWalkable::compute(RecastWalkableResult& result) {
  const Impl& m = *impl_;
  if (!m.haveMesh) throw std::logic_error("RecastWalkable: no input mesh; call setInputMesh() first");
  const RecastWalkableParams& p = params_;
  if (!(p.cellSize > 0.0f) || !(p.cellHeight > 0.0f) || p.walkableHeight < 3 || p.walkableClimb < 0 ||
      p.walkableRadius <= 0 || p.walkableRadius >= 255) {
    throw std::invalid_argument("RecastWalkable: invalid parameters");
  }
  auto fail = [](const char* step) { throw std::runtime_error(std::string("RecastWalkable: ") + step + " failed"); };

  rcContext ctx(false);  // no log, no timers
  const int nv = static_cast<int>(m.vertices.size() / 3);
  const int nt = static_cast<int>(m.triangles.size() / 3);
  const Eigen::Vector3d lo = m.bounds.minCorner(), hi = m.bounds.maxCorner();
  const float bmin[3] = {static_cast<float>(lo.x()), static_cast<float>(lo.z()), static_cast<float>(lo.y())};
  const float bmax[3] = {static_cast<float>(hi.x()), static_cast<float>(hi.z()), static_cast<float>(hi.y())};
  const int width = m.bounds.dims.x(), depth = m.bounds.dims.y();

  // Owned by unique_ptrs with Recast's deleters, so an exception frees them.
  std::unique_ptr<rcHeightfield, void (*)(rcHeightfield*)> solid(rcAllocHeightfield(), rcFreeHeightField);
  std::unique_ptr<rcCompactHeightfield, void (*)(rcCompactHeightfield*)> chf(rcAllocCompactHeightfield(),
                                                                             rcFreeCompactHeightfield);
  if (!solid || !chf) fail("allocation");
  if (!rcCreateHeightfield(&ctx, *solid, width, depth, bmin, bmax, p.cellSize, p.cellHeight))
    fail("rcCreateHeightfield");

  std::vector<unsigned char> areas(static_cast<std::size_t>(nt), RC_NULL_AREA);
  rcMarkWalkableTriangles(&ctx, p.walkableSlopeAngle, m.vertices.data(), nv, m.triangles.data(), nt, areas.data());
  if (!rcRasterizeTriangles(&ctx, m.vertices.data(), nv, m.triangles.data(), areas.data(), nt, *solid,
                            p.walkableClimb)) {
    fail("rcRasterizeTriangles");
  }
  rcFilterLowHangingWalkableObstacles(&ctx, p.walkableClimb, *solid);
  rcFilterLedgeSpans(&ctx, p.walkableHeight, p.walkableClimb, *solid);
  rcFilterWalkableLowHeightSpans(&ctx, p.walkableHeight, *solid);
  if (!rcBuildCompactHeightfield(&ctx, p.walkableHeight, p.walkableClimb, *solid, *chf))
    fail("rcBuildCompactHeightfield");
  solid.reset();  // as Recast's samples do: the solid heightfield is not needed any more
  if (!rcErodeWalkableArea(&ctx, p.walkableRadius, *chf)) fail("rcErodeWalkableArea");

  RecastWalkableResult r;
  r.bounds = m.bounds;
  r.cellSize = p.cellSize;
  r.cellHeight = p.cellHeight;
  r.triangles = static_cast<std::size_t>(nt);
  for (unsigned char a : areas) r.walkableTriangles += a != RC_NULL_AREA ? 1 : 0;
  r.openSpans = static_cast<std::size_t>(chf->spanCount);
  for (int y = 0; y < depth; ++y) {
    for (int x = 0; x < width; ++x) {
      const rcCompactCell& c = chf->cells[x + y * width];
      for (unsigned int i = c.index, e = c.index + c.count; i < e; ++i) {
        if (chf->areas[i] == RC_NULL_AREA) continue;
        ++r.walkableSpans;
        if (collect_) r.walkable.push_back({x, y, static_cast<int>(chf->spans[i].y)});
      }
    }
  }
  result = std::move(r);
}

}  // namespace voxnav::bench
