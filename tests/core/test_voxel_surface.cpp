#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <tuple>
#include <utility>

#include <Eigen/Geometry>

#include <voxnav/core/voxel_surface.h>

using namespace voxnav;

namespace {

double area(const TriangleMesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d p0 = m.vertices[static_cast<std::size_t>(t[0])].cast<double>();
    const Eigen::Vector3d p1 = m.vertices[static_cast<std::size_t>(t[1])].cast<double>();
    const Eigen::Vector3d p2 = m.vertices[static_cast<std::size_t>(t[2])].cast<double>();
    a += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return a;
}

/// Enclosed volume by the divergence theorem: sum of signed tetrahedra from the origin.
/// Positive only when the triangles are wound counter-clockwise seen from outside.
double signedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d p0 = m.vertices[static_cast<std::size_t>(t[0])].cast<double>();
    const Eigen::Vector3d p1 = m.vertices[static_cast<std::size_t>(t[1])].cast<double>();
    const Eigen::Vector3d p2 = m.vertices[static_cast<std::size_t>(t[2])].cast<double>();
    v += p0.dot(p1.cross(p2)) / 6.0;
  }
  return v;
}

/// Closed and consistently oriented: every directed edge (a,b) is matched by as many (b,a).
bool closedAndOriented(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, n] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (reverse == directed.end() || reverse->second != n) return false;
  }
  return true;
}

/// Every undirected edge used by exactly two triangles (a manifold closed surface).
bool everyEdgeUsedTwice(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  for (const auto& [edge, n] : edges) {
    if (n != 2) return false;
  }
  return true;
}

/// Reference: faces between a `value` voxel and anything else, counted one voxel at a time,
/// and the lattice corners those faces touch.
std::pair<std::size_t, std::size_t> referenceFacesAndCorners(const VoxelModel& g, std::uint8_t value) {
  std::size_t faces = 0;
  std::set<std::tuple<int, int, int>> corners;
  const Eigen::Vector3i d = g.dims();
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y)
      for (int x = 0; x < d.x(); ++x) {
        if (g.at(x, y, z) != value) continue;
        for (int a = 0; a < 3; ++a)
          for (int s : {-1, 1}) {
            Eigen::Vector3i n(x, y, z);
            n[a] += s;
            if (g.get(n.x(), n.y(), n.z(), static_cast<std::uint8_t>(value + 1)) == value) continue;
            ++faces;
            for (int i = 0; i < 2; ++i)
              for (int j = 0; j < 2; ++j) {
                Eigen::Vector3i c(x, y, z);
                c[a] += s > 0 ? 1 : 0;
                c[(a + 1) % 3] += i;
                c[(a + 2) % 3] += j;
                corners.insert({c.x(), c.y(), c.z()});
              }
          }
      }
  return {faces, corners.size()};
}

}  // namespace

TEST(VoxelSurface, OneVoxelHasEightVerticesAndTwelveTriangles) {
  VoxelModel g(GridGeometry({3, 3, 3}, {1.0, -2.0, 0.5}, 0.25), kAir);
  g.at(1, 1, 1) = kHard;
  const TriangleMesh m = voxelSurfaceMesh(g, kHard);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  // The vertices are the voxel's corners in world coordinates.
  for (const auto& v : m.vertices) {
    for (int a = 0; a < 3; ++a) {
      const double lo = g.geometry().corner({1, 1, 1})[a], hi = lo + 0.25;
      EXPECT_TRUE(std::abs(v[a] - lo) < 1e-6 || std::abs(v[a] - hi) < 1e-6) << v.transpose();
    }
  }
}

TEST(VoxelSurface, OneVoxelIsClosedWithOutwardNormalsAndAreaSixFaces) {
  const double s = 0.25;
  VoxelModel g(GridGeometry({3, 3, 3}, {1.0, -2.0, 0.5}, s), kAir);
  g.at(1, 1, 1) = kHard;
  const TriangleMesh m = voxelSurfaceMesh(g, kHard);
  EXPECT_TRUE(everyEdgeUsedTwice(m));
  EXPECT_TRUE(closedAndOriented(m));
  EXPECT_NEAR(area(m), 6 * s * s, 1e-9);
  const Eigen::Vector3d centre = g.geometry().center({1, 1, 1});
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d p0 = m.vertices[static_cast<std::size_t>(t[0])].cast<double>();
    const Eigen::Vector3d p1 = m.vertices[static_cast<std::size_t>(t[1])].cast<double>();
    const Eigen::Vector3d p2 = m.vertices[static_cast<std::size_t>(t[2])].cast<double>();
    const Eigen::Vector3d normal = (p1 - p0).cross(p2 - p0);
    EXPECT_GT(normal.dot((p0 + p1 + p2) / 3.0 - centre), 0.0) << "inward triangle " << t.transpose();
  }
  EXPECT_NEAR(signedVolume(m), s * s * s, 1e-9);
}

TEST(VoxelSurface, TwoAdjacentVoxelsHaveTenFaces) {
  const double s = 0.5;
  VoxelModel g(GridGeometry({4, 3, 3}, {0, 0, 0}, s), kAir);
  g.at(1, 1, 1) = kHard;
  g.at(2, 1, 1) = kHard;
  const TriangleMesh m = voxelSurfaceMesh(g, kHard);
  EXPECT_EQ(m.triangles.size(), 20u);
  EXPECT_EQ(m.vertices.size(), 12u);
  EXPECT_TRUE(everyEdgeUsedTwice(m));
  EXPECT_TRUE(closedAndOriented(m));
  EXPECT_NEAR(area(m), 10 * s * s, 1e-9);
  EXPECT_NEAR(signedVolume(m), 2 * s * s * s, 1e-9);
}

TEST(VoxelSurface, TheGridBoundaryCountsAsOutside) {
  VoxelModel g(GridGeometry({2, 2, 2}, {0, 0, 0}, 1.0), kHard);
  const TriangleMesh m = voxelSurfaceMesh(g, kHard);
  EXPECT_EQ(m.triangles.size(), 48u);  // 24 outer faces, none inside
  EXPECT_EQ(m.vertices.size(), 26u);   // 27 lattice corners minus the hidden centre
  EXPECT_NEAR(signedVolume(m), 8.0, 1e-9);
}

TEST(VoxelSurface, AnotherValueGivesTheComplementSurface) {
  VoxelModel g(GridGeometry({3, 3, 3}, {0, 0, 0}, 1.0), kAir);
  g.at(1, 1, 1) = kHard;
  const TriangleMesh air = voxelSurfaceMesh(g, kAir);
  // 26 air voxels: the outer box (54 faces) plus the 6 faces around the hole, wound inwards.
  EXPECT_EQ(air.triangles.size(), 2u * (54 + 6));
  EXPECT_NEAR(signedVolume(air), 26.0, 1e-9);
  EXPECT_TRUE(closedAndOriented(air));
}

TEST(VoxelSurface, NoMatchingVoxelsGiveAnEmptyMesh) {
  const VoxelModel g(GridGeometry({4, 4, 4}, {0, 0, 0}, 0.1), kAir);
  EXPECT_TRUE(voxelSurfaceMesh(g, kHard).empty());
  EXPECT_TRUE(voxelSurfaceMesh(VoxelModel(), kHard).vertices.empty());
}

TEST(VoxelSurface, RandomWorldsAgreeWithTheReference) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const double s = 0.05 + 0.01 * trial;
    VoxelModel g(GridGeometry({9, 7, 5}, {-1.5 + trial, 0.25, 2.0}, s), kAir);
    std::bernoulli_distribution hard(0.15 + 0.03 * trial);
    for (auto& v : g.values()) v = hard(rng) ? kHard : kAir;
    const TriangleMesh m = voxelSurfaceMesh(g, kHard);
    const auto [faces, corners] = referenceFacesAndCorners(g, kHard);
    EXPECT_EQ(m.triangles.size(), 2 * faces) << "trial " << trial;
    EXPECT_EQ(m.vertices.size(), corners) << "trial " << trial;
    EXPECT_TRUE(closedAndOriented(m)) << "trial " << trial;
    EXPECT_NEAR(area(m), static_cast<double>(faces) * s * s, 1e-6 * static_cast<double>(faces)) << "trial " << trial;
    EXPECT_NEAR(signedVolume(m), static_cast<double>(g.count(kHard)) * s * s * s, 1e-4) << "trial " << trial;
  }
}
