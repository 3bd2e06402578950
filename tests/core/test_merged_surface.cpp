// Merged voxel faces (core/merged_surface.h) against the obvious reference: every voxel face
// enumerated one by one.

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <tuple>

#include <Eigen/Geometry>

#include <voxnav/core/merged_surface.h>

using namespace voxnav;

namespace {

// A unit face: normal axis, orientation, the lattice corner of its minimum (plane coordinate on the axis).
using UnitFace = std::tuple<int, bool, int, int, int>;

std::set<UnitFace> referenceBoundary(const VoxelModel& grid, const VoxelValueSet& inside) {
  std::set<UnitFace> faces;
  const Eigen::Vector3i n = grid.dims();
  auto in = [&](Eigen::Vector3i v) { return (v.array() >= 0).all() && (v.array() < n.array()).all() && inside[grid.at(v)]; };
  for (int z = 0; z < n.z(); ++z) {
    for (int y = 0; y < n.y(); ++y) {
      for (int x = 0; x < n.x(); ++x) {
        const Eigen::Vector3i v(x, y, z);
        if (!in(v)) continue;
        for (int a = 0; a < 3; ++a) {
          for (int s = 0; s < 2; ++s) {
            Eigen::Vector3i nb = v;
            nb[a] += s == 1 ? 1 : -1;
            if (in(nb)) continue;
            Eigen::Vector3i lo = v;
            if (s == 1) lo[a] += 1;
            faces.emplace(a, s == 1, lo.x(), lo.y(), lo.z());
          }
        }
      }
    }
  }
  return faces;
}

// The quads cut back into unit faces; a face covered twice is reported through `twice`.
std::map<UnitFace, std::uint32_t> unitFacesOf(const std::vector<VoxelQuad>& quads, int* twice) {
  std::map<UnitFace, std::uint32_t> faces;
  for (const VoxelQuad& q : quads) {
    const int u = (q.axis + 1) % 3, w = (q.axis + 2) % 3;
    for (int i = 0; i < q.width; ++i) {
      for (int k = 0; k < q.height; ++k) {
        Eigen::Vector3i lo = q.lo;
        lo[u] += i;
        lo[w] += k;
        if (!faces.emplace(UnitFace{q.axis, q.positive, lo.x(), lo.y(), lo.z()}, q.label).second) ++*twice;
      }
    }
  }
  return faces;
}

VoxelModel randomWorld(std::mt19937& rng, const Eigen::Vector3i& dims, double fill, int classes) {
  GridGeometry g;
  g.dims = dims;
  g.voxelSize = 0.1;
  VoxelModel m(g, 0);
  std::bernoulli_distribution on(fill);
  std::uniform_int_distribution<int> cls(1, classes);
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = on(rng) ? static_cast<std::uint8_t>(cls(rng)) : 0;
  return m;
}

}  // namespace

TEST(MergedSurface, CoversEveryBoundaryFaceOnceOnRandomWorlds) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    std::uniform_int_distribution<int> side(1, 9);
    const VoxelModel m = randomWorld(rng, {side(rng), side(rng), side(rng)}, 0.2 + 0.02 * trial, 3);
    const VoxelValueSet inside = trial % 2 == 0 ? voxelValueSet({1}) : voxelValueSet({1, 3});
    int twice = 0;
    const std::map<UnitFace, std::uint32_t> got = unitFacesOf(mergedBoundaryQuads(m, inside), &twice);
    const std::set<UnitFace> want = referenceBoundary(m, inside);
    EXPECT_EQ(twice, 0) << "trial " << trial;
    ASSERT_EQ(got.size(), want.size()) << "trial " << trial;
    for (const UnitFace& f : want) EXPECT_TRUE(got.count(f)) << "trial " << trial;
  }
}

TEST(MergedSurface, ABoxIsSixQuadsAndTwelveTrianglesWithEightSharedCorners) {
  GridGeometry g;
  g.dims = {6, 5, 4};
  g.voxelSize = 0.5;
  g.origin = {1.0, 2.0, 3.0};
  VoxelModel m(g, 0);
  for (int z = 1; z < 3; ++z)
    for (int y = 1; y < 4; ++y)
      for (int x = 1; x < 5; ++x) m.at(x, y, z) = 1;
  const std::vector<VoxelQuad> quads = mergedBoundaryQuads(m, voxelValueSet({1}));
  ASSERT_EQ(quads.size(), 6u);
  const TriangleMesh mesh = quadsToMesh(g, quads, /*shareVertices=*/true);
  EXPECT_EQ(mesh.triangles.size(), 12u);
  EXPECT_EQ(mesh.vertices.size(), 8u);
  // Closed and wound outwards: the divergence theorem gives the box's volume, 4 x 3 x 2 voxels.
  double volume = 0.0, area = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t.x()].cast<double>(), b = mesh.vertices[t.y()].cast<double>(),
                          c = mesh.vertices[t.z()].cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  EXPECT_NEAR(volume, 24 * 0.125, 1e-9);
  EXPECT_NEAR(area, 2 * (4 * 3 + 4 * 2 + 3 * 2) * 0.25, 1e-9);
  // The corners are the lattice corners of the box.
  Eigen::Vector3f lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const Eigen::Vector3f& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3f(1.5f, 2.5f, 3.5f)));
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3f(3.5f, 4.0f, 4.5f)));
}

TEST(MergedSurface, UnsharedVerticesCarryTheirQuadsLabel) {
  GridGeometry g;
  g.dims = {4, 4, 4};
  const std::vector<VoxelQuad> quads = mergedTopQuads(g.dims, {{{0, 0, 1}, 5}, {{1, 0, 1}, 5}, {{3, 3, 2}, 9}});
  std::vector<std::uint32_t> labels;
  const TriangleMesh mesh = quadsToMesh(g, quads, /*shareVertices=*/false, &labels);
  ASSERT_EQ(quads.size(), 2u);
  ASSERT_EQ(mesh.vertices.size(), 8u);
  ASSERT_EQ(labels.size(), 8u);
  EXPECT_EQ(std::count(labels.begin(), labels.end(), 5u), 4);
  EXPECT_EQ(std::count(labels.begin(), labels.end(), 9u), 4);
  // Top faces lie on the voxel's upper plane and face up (counter-clockwise seen from +z).
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3f nrm = (mesh.vertices[t.y()] - mesh.vertices[t.x()]).cross(mesh.vertices[t.z()] - mesh.vertices[t.x()]);
    EXPECT_GT(nrm.z(), 0.0f);
  }
}

TEST(MergedTopQuads, MergeOnlyEqualLabelsAndCoverEveryCellOnce) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::Vector3i dims(1 + trial % 9, 1 + (trial * 5) % 8, 1 + trial % 4);
    std::vector<LabelledVoxel> cells;
    std::map<UnitFace, std::uint32_t> want;
    std::uniform_int_distribution<int> label(0, 3);
    for (int z = 0; z < dims.z(); ++z)
      for (int y = 0; y < dims.y(); ++y)
        for (int x = 0; x < dims.x(); ++x) {
          const int l = label(rng);
          if (l == 0) continue;
          cells.push_back({{x, y, z}, static_cast<std::uint32_t>(l)});
          want[UnitFace{2, true, x, y, z + 1}] = static_cast<std::uint32_t>(l);
        }
    int twice = 0;
    const std::map<UnitFace, std::uint32_t> got = unitFacesOf(mergedTopQuads(dims, cells), &twice);
    EXPECT_EQ(twice, 0);
    EXPECT_EQ(got, want) << "trial " << trial;
  }
}
