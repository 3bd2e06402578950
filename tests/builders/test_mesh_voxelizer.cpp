// MeshVoxelizer: the separating-axis test against polygon clipping, the surface against every
// triangle tested with every voxel, the filling against point-in-box on random worlds, and
// voxel sets the geometry implies (a cube, a ramp, a thin wall at 45 degrees).

#include <voxnav/builders/mesh_voxelizer.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <random>
#include <vector>

namespace voxnav {
namespace {

using Vec3 = Eigen::Vector3d;

/// Appends a box [lo, hi] (its own frame), rotated by `r` about `pivot`, wound outward.
void appendBox(TriangleMesh& mesh, const Vec3& lo, const Vec3& hi, const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity(),
               const Vec3& pivot = Vec3::Zero(), bool inward = false) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int i = 0; i < 8; ++i) {
    const Vec3 p((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    mesh.vertices.push_back((r * (p - pivot) + pivot).cast<float>());
  }
  // Faces as quads (a, b, c, d) counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    if (inward) {
      mesh.triangles.emplace_back(base + q[0], base + q[2], base + q[1]);
      mesh.triangles.emplace_back(base + q[0], base + q[3], base + q[2]);
    } else {
      mesh.triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
      mesh.triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
    }
  }
}

Eigen::Matrix3d rotation(double ax, double ay, double az) {
  return (Eigen::AngleAxisd(az, Vec3::UnitZ()) * Eigen::AngleAxisd(ay, Vec3::UnitY()) *
          Eigen::AngleAxisd(ax, Vec3::UnitX()))
      .toRotationMatrix();
}

/// Reference overlap: the triangle clipped by the six half-spaces of the closed box is not empty.
bool clippedPolygonOverlaps(const Vec3& lo, const std::array<Vec3, 3>& tri) {
  std::vector<Vec3> poly(tri.begin(), tri.end());
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const double bound = lo[axis] + side;
      auto inside = [&](const Vec3& p) { return side == 0 ? p[axis] >= bound : p[axis] <= bound; };
      std::vector<Vec3> out;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec3& a = poly[i];
        const Vec3& b = poly[(i + 1) % poly.size()];
        if (inside(a)) out.push_back(a);
        if (inside(a) != inside(b)) out.push_back(a + (b - a) * ((bound - a[axis]) / (b[axis] - a[axis])));
      }
      poly.swap(out);
      if (poly.empty()) return false;
    }
  }
  return true;
}

TEST(TriangleOverlapsBox, AgreesWithPolygonClippingOnRandomTriangles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-1.5, 2.5), small(-0.4, 0.4);
  int overlaps = 0;
  for (int n = 0; n < 40000; ++n) {
    std::array<Vec3, 3> t;
    const Vec3 c(pos(rng), pos(rng), pos(rng));
    const bool tiny = n % 2 == 0;
    for (auto& v : t) v = tiny ? Vec3(c + Vec3(small(rng), small(rng), small(rng))) : Vec3(pos(rng), pos(rng), pos(rng));
    const bool expected = clippedPolygonOverlaps(Vec3::Zero(), t);
    ASSERT_EQ(triangleOverlapsBox(Vec3::Zero(), t[0], t[1], t[2]), expected) << "triangle " << n;
    overlaps += expected;
  }
  EXPECT_GT(overlaps, 4000);   // both outcomes are exercised
  EXPECT_LT(overlaps, 36000);
}

TEST(TriangleOverlapsBox, TouchingCountsAndAGapDoesNot) {
  // A triangle in the plane x = 1 touches the box [0,1]^3; one at x = 1.001 does not.
  EXPECT_TRUE(triangleOverlapsBox(Vec3::Zero(), Vec3(1, 0.2, 0.2), Vec3(1, 0.8, 0.2), Vec3(1, 0.5, 0.9)));
  EXPECT_FALSE(triangleOverlapsBox(Vec3::Zero(), Vec3(1.001, 0.2, 0.2), Vec3(1.001, 0.8, 0.2), Vec3(1.001, 0.5, 0.9)));
  // A large triangle whose plane cuts the box although no vertex is near it.
  EXPECT_TRUE(triangleOverlapsBox(Vec3::Zero(), Vec3(-10, -10, 0.5), Vec3(10, -10, 0.5), Vec3(0, 10, 0.5)));
  // Its plane meets the box's bounding region but an edge axis separates them.
  EXPECT_FALSE(triangleOverlapsBox(Vec3::Zero(), Vec3(1.2, -0.5, 0.5), Vec3(2.5, 0.8, 0.5), Vec3(2.5, -0.5, 0.5)));
}

/// Every voxel tested against every triangle, with the voxelizer's tie-break (the header).
VoxelModel bruteForceSurface(const TriangleMesh& mesh, const GridGeometry& g) {
  VoxelModel model(g, kAir);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    std::array<Vec3, 3> q;
    for (int k = 0; k < 3; ++k)
      q[static_cast<std::size_t>(k)] = (mesh.vertices[static_cast<std::size_t>(t[k])].cast<double>() - g.origin) / g.voxelSize;
    const Vec3 n = (q[1] - q[0]).cross(q[2] - q[0]);
    if (n.norm() == 0.0) continue;
    for (int k = 0; k < 3; ++k) {
      const double extent = std::max({q[0][k], q[1][k], q[2][k]}) - std::min({q[0][k], q[1][k], q[2][k]});
      if (extent < kTieShift) {
        for (auto& v : q) v[k] -= std::copysign(2 * kTieShift, n[k]);
        break;
      }
    }
    for (int z = 0; z < g.dims.z(); ++z)
      for (int y = 0; y < g.dims.y(); ++y)
        for (int x = 0; x < g.dims.x(); ++x)
          if (triangleOverlapsBox(Vec3(x, y, z), q[0], q[1], q[2], kTieShift)) model.at(x, y, z) = kHard;
  }
  return model;
}

std::size_t differingVoxels(const VoxelModel& a, const VoxelModel& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

TEST(MeshVoxelizer, SurfaceEqualsEveryTriangleAgainstEveryVoxelOnRandomSoups) {
  std::mt19937 rng(11);
  const GridGeometry g(Eigen::Vector3i(13, 11, 9), Vec3(-0.3, 0.2, -0.1), 0.1);
  std::uniform_real_distribution<double> x(-0.5, 1.2), y(0.0, 1.4), z(-0.3, 0.9), off(-0.08, 0.08);
  for (int world = 0; world < 6; ++world) {
    TriangleMesh mesh;
    for (int t = 0; t < 60; ++t) {
      const int base = static_cast<int>(mesh.vertices.size());
      const Vec3 c(x(rng), y(rng), z(rng));
      for (int k = 0; k < 3; ++k) {
        // Some triangles are slivers across the grid, some tiny, some voxel-aligned.
        Vec3 p = t % 3 == 0 ? Vec3(x(rng), y(rng), z(rng)) : Vec3(c + Vec3(off(rng), off(rng), off(rng)));
        if (t % 7 == 0) p = (p / 0.1).array().round().matrix() * 0.1;
        mesh.vertices.push_back(p.cast<float>());
      }
      // Every fifth triangle flat in x, y or z (the faces of a building), some on a voxel plane.
      if (t % 5 == 1) {
        const int axis = t % 3;
        const float value = t % 2 == 0 ? mesh.vertices[static_cast<std::size_t>(base)][axis]
                                       : static_cast<float>(g.origin[axis] + 0.1 * (3 + t % 4));
        for (int k = 0; k < 3; ++k) mesh.vertices[static_cast<std::size_t>(base + k)][axis] = value;
      }
      mesh.triangles.emplace_back(base, base + 1, base + 2);
    }
    MeshVoxelizeOptions none;
    none.fill = MeshFill::None;
    MeshVoxelizerStats stats;
    const VoxelModel fast = voxelizeMesh(mesh, g, none, &stats);
    const VoxelModel reference = bruteForceSurface(mesh, g);
    EXPECT_EQ(differingVoxels(fast, reference), 0u) << "world " << world;
    EXPECT_GT(reference.count(kHard), 50u);
    EXPECT_LE(stats.overlapTests, g.voxelCount() * mesh.triangles.size() / 20);  // culled, not brute force
  }
}

TEST(MeshVoxelizer, FillingMatchesPointInBoxOnRandomRotatedBoxes) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(0.3, 2.7), size(0.15, 1.2), angle(-3.1, 3.1);
  const GridGeometry g(Eigen::Vector3i(30, 30, 30), Vec3::Zero(), 0.1);
  for (int world = 0; world < 5; ++world) {
    TriangleMesh mesh;
    struct Box {
      Vec3 lo, hi, pivot;
      Eigen::Matrix3d r;
    };
    std::vector<Box> boxes;
    for (int b = 0; b < 6; ++b) {
      Box box;
      box.pivot = Vec3(pos(rng), pos(rng), pos(rng));
      const Vec3 half(size(rng) / 2, size(rng) / 2, size(rng) / 2);
      box.lo = box.pivot - half;
      box.hi = box.pivot + half;
      box.r = rotation(angle(rng), angle(rng), angle(rng));
      appendBox(mesh, box.lo, box.hi, box.r, box.pivot);
      boxes.push_back(box);
    }
    MeshVoxelizeOptions none, closed;
    none.fill = MeshFill::None;
    MeshVoxelizerStats stats;
    const VoxelModel surface = voxelizeMesh(mesh, g, none);
    const VoxelModel filled = voxelizeMesh(mesh, g, closed, &stats);
    EXPECT_EQ(stats.unclosedColumns, 0u);
    std::size_t inside = 0, mismatches = 0;
    for (int z = 0; z < g.dims.z(); ++z)
      for (int y = 0; y < g.dims.y(); ++y)
        for (int x = 0; x < g.dims.x(); ++x) {
          const Vec3 c = g.center(Eigen::Vector3i(x, y, z));
          bool in = false;
          for (const Box& b : boxes) {
            const Vec3 local = b.r.transpose() * (c - b.pivot) + b.pivot;
            in = in || ((local.array() > b.lo.array()).all() && (local.array() < b.hi.array()).all());
          }
          inside += in;
          const bool expected = in || surface.at(x, y, z) == kHard;
          mismatches += expected != (filled.at(x, y, z) == kHard);
        }
    EXPECT_EQ(mismatches, 0u) << "world " << world;
    EXPECT_GT(inside, 100u);
  }
}

TEST(MeshVoxelizer, AlignedUnitCubeGivesExactlyItsVoxels) {
  TriangleMesh cube;
  appendBox(cube, Vec3::Zero(), Vec3::Ones());
  MeshVoxelizer voxelizer;
  voxelizer.setInputMesh(cube);
  voxelizer.setVoxelSize(0.25);
  VoxelModel model;
  voxelizer.compute(model);
  // One voxel of air on each side of the 4 x 4 x 4 voxels of the cube.
  EXPECT_EQ(model.dims(), Eigen::Vector3i(6, 6, 6));
  EXPECT_TRUE(model.geometry().origin.isApprox(Vec3::Constant(-0.25)));
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 6; ++x) {
        const bool in = x >= 1 && x <= 4 && y >= 1 && y <= 4 && z >= 1 && z <= 4;
        ASSERT_EQ(model.at(x, y, z) == kHard, in) << x << " " << y << " " << z;
      }
  EXPECT_EQ(voxelizer.stats().surfaceVoxels, 56u);  // the 4^3 shell
  EXPECT_EQ(voxelizer.stats().filledVoxels, 8u);    // its 2^3 inside
  voxelizer.setFill(MeshFill::None);
  voxelizer.compute(model);
  EXPECT_EQ(model.count(kHard), 56u);
}

TEST(MeshVoxelizer, SlopedRampGivesTheVoxelsItsSolidMeets) {
  // A wedge 2 m long, 1 m wide rising to 0.5 m (a 14 degree ramp), at 12.5 cm voxels: every
  // coordinate is exact in binary, so the expected set follows from the open solid exactly.
  const double L = 2.0, W = 1.0, H = 0.5, s = 0.125;
  TriangleMesh ramp;
  ramp.vertices = {{0, 0, 0}, {2, 0, 0}, {2, 0, 0.5}, {0, 1, 0}, {2, 1, 0}, {2, 1, 0.5}};
  ramp.triangles = {{0, 1, 2}, {3, 5, 4},   // sides y = 0 (normal -y) and y = 1 (+y)
                    {0, 3, 4}, {0, 4, 1},   // bottom (-z)
                    {1, 4, 5}, {1, 5, 2},   // end x = 2 (+x)
                    {0, 2, 5}, {0, 5, 3}};  // the slope
  MeshVoxelizer voxelizer;
  voxelizer.setInputMesh(ramp);
  voxelizer.setVoxelSize(s);
  VoxelModel model;
  voxelizer.compute(model);
  const GridGeometry& g = model.geometry();
  EXPECT_EQ(voxelizer.stats().unclosedColumns, 0u);
  std::size_t expectedCount = 0;
  for (int z = 0; z < g.dims.z(); ++z)
    for (int y = 0; y < g.dims.y(); ++y)
      for (int x = 0; x < g.dims.x(); ++x) {
        const Vec3 lo = g.origin + Vec3(x, y, z) * s, hi = lo + Vec3::Constant(s);
        // The open box meets the closed wedge {0<=x<=L, 0<=y<=W, 0<=z<=x H/L} with positive measure.
        const bool meets = hi.x() > 0 && lo.x() < L && hi.y() > 0 && lo.y() < W && hi.z() > 0 && lo.z() < hi.x() * H / L;
        expectedCount += meets;
        ASSERT_EQ(model.at(x, y, z) == kHard, meets) << x << " " << y << " " << z;
      }
  // Column i (1..16, x in [(i-1) s, i s]) holds ceil(i / 4) voxels; 8 rows across.
  EXPECT_EQ(expectedCount, 4u * (1 + 2 + 3 + 4) * 8u);
}

/// Air voxels reachable face to face from `seed` (hard voxels block).
std::vector<char> reachableAir(const VoxelModel& model, const Eigen::Vector3i& seed) {
  const GridGeometry& g = model.geometry();
  std::vector<char> seen(model.size(), 0);
  std::queue<Eigen::Vector3i> open;
  open.push(seed);
  seen[g.index(seed)] = 1;
  const int steps[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (!open.empty()) {
    const Eigen::Vector3i v = open.front();
    open.pop();
    for (const auto& s : steps) {
      const Eigen::Vector3i w(v.x() + s[0], v.y() + s[1], v.z() + s[2]);
      if (!g.contains(w) || seen[g.index(w)] || model[g.index(w)] == kHard) continue;
      seen[g.index(w)] = 1;
      open.push(w);
    }
  }
  return seen;
}

TEST(MeshVoxelizer, ThinWallsAtAnAngleDoNotLeak) {
  // Walls 1 cm thick (a fifth of a voxel) through the whole grid, turned about one and two axes.
  const GridGeometry g(Eigen::Vector3i(40, 40, 30), Vec3::Zero(), 0.05);
  const Vec3 centre = g.origin + g.dims.cast<double>() * g.voxelSize / 2;
  for (const Eigen::Matrix3d& r : {rotation(0, 0, M_PI / 4), rotation(0.3, 0, M_PI / 4), rotation(0.61, 0.37, 1.1)}) {
    for (MeshFill fill : {MeshFill::None, MeshFill::Closed}) {
      TriangleMesh wall;
      appendBox(wall, centre - Vec3(0.005, 5, 5), centre + Vec3(0.005, 5, 5), r, centre);
      MeshVoxelizeOptions options;
      options.fill = fill;
      const VoxelModel model = voxelizeMesh(wall, g, options);
      const Vec3 normal = r * Vec3::UnitX();
      // Seed on the negative side, 0.3 m from the wall.
      const Eigen::Vector3i seed = ((centre - 0.3 * normal - g.origin) / g.voxelSize).cast<int>();
      ASSERT_NE(model[g.index(seed)], kHard);
      const std::vector<char> seen = reachableAir(model, seed);
      std::size_t leaked = 0, sameSide = 0;
      for (int z = 0; z < g.dims.z(); ++z)
        for (int y = 0; y < g.dims.y(); ++y)
          for (int x = 0; x < g.dims.x(); ++x) {
            if (!seen[g.index(x, y, z)]) continue;
            const double side = normal.dot(g.center(Eigen::Vector3i(x, y, z)) - centre);
            (side > 0 ? leaked : sameSide) += 1;
          }
      EXPECT_EQ(leaked, 0u);
      EXPECT_GT(sameSide, g.voxelCount() / 4);
    }
  }
}

TEST(MeshVoxelizer, CavitiesAndInwardShellsStayAirOpenShellsAreNotFilled) {
  const GridGeometry g(Eigen::Vector3i(24, 24, 24), Vec3::Zero(), 0.1);
  // A hollow box: outer shell outward, inner shell inward (a room inside a solid).
  TriangleMesh hollow;
  appendBox(hollow, Vec3::Constant(0.3), Vec3::Constant(2.1));
  appendBox(hollow, Vec3::Constant(0.8), Vec3::Constant(1.6), Eigen::Matrix3d::Identity(), Vec3::Zero(), true);
  MeshVoxelizerStats stats;
  const VoxelModel model = voxelizeMesh(hollow, g, {}, &stats);
  EXPECT_EQ(stats.unclosedColumns, 0u);
  EXPECT_EQ(model.at(12, 12, 12), kAir);  // the cavity's centre (1.25 m)
  EXPECT_EQ(model.at(5, 12, 12), kHard);  // in the solid wall (0.55 m)
  // A box modelled from inside only (a room's walls facing in): nothing filled.
  TriangleMesh room;
  appendBox(room, Vec3::Constant(0.3), Vec3::Constant(2.1), Eigen::Matrix3d::Identity(), Vec3::Zero(), true);
  MeshVoxelizeOptions none;
  none.fill = MeshFill::None;
  EXPECT_EQ(differingVoxels(voxelizeMesh(room, g), voxelizeMesh(room, g, none)), 0u);
  // An open box (no top): its columns do not balance and are left unfilled.
  TriangleMesh open;
  appendBox(open, Vec3::Constant(0.3), Vec3::Constant(2.1));
  open.triangles.erase(open.triangles.begin() + 2, open.triangles.begin() + 4);  // the top face
  const VoxelModel openModel = voxelizeMesh(open, g, {}, &stats);
  EXPECT_GT(stats.unclosedColumns, 0u);
  EXPECT_EQ(openModel.at(12, 12, 12), kAir);
  // An open sheet over a closed box (a covering over a slab) leaves the box's filling alone,
  // whether the parts come from shared vertices or are given.
  TriangleMesh boxAndSheet;
  appendBox(boxAndSheet, Vec3::Constant(0.3), Vec3(2.1, 2.1, 1.0));
  const int base = static_cast<int>(boxAndSheet.vertices.size());
  boxAndSheet.vertices.insert(boxAndSheet.vertices.end(), {{0.1f, 0.1f, 1.5f}, {2.2f, 0.1f, 1.5f}, {2.2f, 2.2f, 1.5f}});
  boxAndSheet.triangles.emplace_back(base, base + 1, base + 2);
  for (bool given : {false, true}) {
    MeshVoxelizeOptions options;
    if (given) {
      options.parts.assign(boxAndSheet.triangles.size(), 0);
      options.parts.back() = 1;
    }
    const VoxelModel m = voxelizeMesh(boxAndSheet, g, options, &stats);
    EXPECT_EQ(m.at(12, 12, 6), kHard) << "parts given: " << given;  // inside the box (0.65 m)
    EXPECT_EQ(m.at(12, 12, 12), kAir) << "parts given: " << given;  // between the box and the sheet
    EXPECT_GT(stats.unclosedColumns, 0u);
  }
}

TEST(MeshVoxelizer, SameBytesForAnyThreadCount) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(0.2, 4.8), size(0.1, 1.5), angle(-3, 3);
  TriangleMesh mesh;
  for (int b = 0; b < 40; ++b) {
    const Vec3 c(pos(rng), pos(rng), pos(rng) / 2);
    const Vec3 h(size(rng), size(rng), size(rng));
    appendBox(mesh, c - h / 2, c + h / 2, rotation(angle(rng), angle(rng), angle(rng)), c);
  }
  const GridGeometry g = meshGridGeometry(mesh, 0.05);
  MeshVoxelizeOptions one, many;
  one.threads = 1;
  many.threads = 5;
  EXPECT_EQ(differingVoxels(voxelizeMesh(mesh, g, one), voxelizeMesh(mesh, g, many)), 0u);
}

TEST(MeshVoxelizer, GridAlignsToTheVoxelSizeAndClipsToAGivenGrid) {
  TriangleMesh cube;
  appendBox(cube, Vec3(0.12, -0.31, 1.0), Vec3(1.07, 0.4, 1.5));
  const GridGeometry g = meshGridGeometry(cube, 0.1, 2);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::remainder(g.origin[k], 0.1), 0.0, 1e-9);
  EXPECT_LE(g.origin.x(), 0.12 - 0.2 + 1e-9);
  EXPECT_GE(g.origin.x() + g.dims.x() * 0.1, 1.07 + 0.2 - 1e-9);
  // Clipped to a grid that holds only the lower half: no write outside, the part inside hard.
  const GridGeometry half(Eigen::Vector3i(20, 20, 3), Vec3(0, -0.5, 1.0), 0.1);
  MeshVoxelizerStats stats;
  const VoxelModel model = voxelizeMesh(cube, half, {}, &stats);
  EXPECT_EQ(model.at(5, 5, 1), kHard);
  EXPECT_EQ(stats.outsideTriangles, 2u);  // the top face
}

TEST(MeshVoxelizer, BadParameterNamesClassAndParameter) {
  MeshVoxelizer voxelizer;
  VoxelModel model;
  EXPECT_THROW(voxelizer.compute(model), std::logic_error);
  TriangleMesh cube;
  appendBox(cube, Vec3::Zero(), Vec3::Ones());
  voxelizer.setInputMesh(cube);
  try {
    voxelizer.compute(model);
    FAIL() << "no voxel size";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("MeshVoxelizer: parameter 'voxelSize'"), std::string::npos) << e.what();
  }
  voxelizer.setVoxelSize(0.1);
  voxelizer.setPadding(-1);
  EXPECT_THROW(voxelizer.compute(model), std::invalid_argument);
  const TriangleMesh empty;
  voxelizer.setInputMesh(empty);
  voxelizer.setPadding(1);
  try {
    voxelizer.compute(model);
    FAIL() << "empty mesh";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no triangle"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace voxnav

namespace voxnav {
namespace {

TEST(MeshVoxelizer, NearlyVerticalFacesNeverFillBeyondTheirHeight) {
  // Walls leaning by a fraction of the plan lattice (their faces' plan projections are slivers
  // a column centre can fall into): the filling stays within the walls' height, wherever they are.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> pos(0.6, 1.4), lean(0.00005, 0.0005), angle(0.0, 3.14);
  const GridGeometry g(Eigen::Vector3i(40, 40, 30), Vec3(0, 0, -0.25), 0.05);
  for (int n = 0; n < 300; ++n) {
    TriangleMesh wall;
    appendBox(wall, Vec3(0, 0, 0), Vec3(0.2, 0.8, 1.0));
    const double l = lean(rng);
    for (std::size_t v = 4; v < 8; ++v) wall.vertices[v].x() += static_cast<float>(l);  // the top
    const Eigen::Matrix3d r = rotation(0, 0, angle(rng));
    const Vec3 at(pos(rng), pos(rng), 0.0);
    for (Eigen::Vector3f& v : wall.vertices) v = (r * v.cast<double>() + at).cast<float>();
    const VoxelModel model = voxelizeMesh(wall, g);
    std::size_t outside = 0;
    for (int z = 0; z < g.dims.z(); ++z) {
      const double zc = g.center(Eigen::Vector3i(0, 0, z)).z();
      if (zc > -0.05 && zc < 1.05) continue;
      for (int y = 0; y < g.dims.y(); ++y)
        for (int x = 0; x < g.dims.x(); ++x) outside += model.at(x, y, z) == kHard;
    }
    ASSERT_EQ(outside, 0u) << "wall " << n << " leaning " << l << " m";
  }
}

}  // namespace
}  // namespace voxnav
