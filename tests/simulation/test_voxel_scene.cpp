// VoxelScene: exact first blocking voxel. The box room gives analytic distances; a plain
// cell-by-cell Amanatides-Woo walk (written here, following voxel_scene.h word for word) is the
// reference the accelerated traversal must equal on random worlds, bit for bit.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <voxnav/simulation/voxel_scene.h>

#include "scan_worlds.h"

namespace voxnav {
namespace {

constexpr float kNoHit = std::numeric_limits<float>::infinity();

/// The reference: the walk of voxel_scene.h, one cell at a time, from the cell of the origin
/// (outside cells included) until the ray has passed tFar or left the grid for good.
VoxelHit referenceWalk(const VoxelModel& model, ClassScheme scheme, bool unknownBlocks, const Eigen::Vector3f& o,
                       const Eigen::Vector3f& d, float tNear, float tFar) {
  const GridGeometry& g = model.geometry();
  float ol[3], m[3], tn[3];
  int step[3], c[3], np[3];
  for (int a = 0; a < 3; ++a) {
    ol[a] = static_cast<float>((static_cast<double>(o[a]) - g.origin[a]) / g.voxelSize);
    m[a] = d[a] == 0.0f ? kNoHit : static_cast<float>(g.voxelSize / static_cast<double>(d[a]));
    // The walk starts before every crossing at t >= 0, so that those at t = 0 (an origin on a
    // lattice plane) are taken in walk order too: the cell below an integer ol when moving up.
    c[a] = d[a] > 0 && std::isfinite(m[a]) ? static_cast<int>(std::ceil(ol[a])) - 1 : static_cast<int>(std::floor(ol[a]));
    if (!std::isfinite(m[a])) {
      step[a] = 0;
      tn[a] = kNoHit;
      np[a] = 0;
    } else {
      step[a] = d[a] > 0 ? 1 : -1;
      np[a] = step[a] > 0 ? c[a] + 1 : c[a];
      tn[a] = (static_cast<float>(np[a]) - ol[a]) * m[a];
    }
  }
  auto blocking = [&](int x, int y, int z) {
    const std::uint8_t v = model.at(x, y, z);
    if (scheme == ClassScheme::Model) return v == kHard;
    return v == kCarvedHard || (unknownBlocks && v == kUnknown);
  };
  if (step[0] == 0 && step[1] == 0 && step[2] == 0) return VoxelHit{};  // a zero direction hits nothing
  // The origin's cell was entered through the last of its entry planes (behind the origin, or
  // at it when the origin lies on that plane).
  float entry = -kNoHit;
  int entryAxis = -1;
  for (int a = 0; a < 3; ++a) {
    if (step[a] == 0) continue;
    const float t = (static_cast<float>(step[a] > 0 ? c[a] : c[a] + 1) - ol[a]) * m[a];
    if (t >= entry) entry = t, entryAxis = a;
  }
  VoxelHit miss;
  for (;;) {
    int e = 0;
    for (int a = 1; a < 3; ++a) {
      if (tn[a] < tn[e]) e = a;  // strict: at ties the lower axis goes first
    }
    const float exit = tn[e];
    if (g.contains(c[0], c[1], c[2]) && blocking(c[0], c[1], c[2]) && exit > tNear && entry <= tFar) {
      VoxelHit h;
      h.hit = true;
      h.distance = std::max(entry, tNear);
      h.voxel = Eigen::Vector3i(c[0], c[1], c[2]);
      if (entryAxis >= 0 && entry >= 0.0f) {
        h.normal.setZero();
        h.normal[entryAxis] = step[entryAxis] > 0 ? -1.0f : 1.0f;
      } else {
        h.normal = -d;
      }
      return h;
    }
    if (entry > tFar) return miss;
    for (int a = 0; a < 3; ++a) {
      if ((c[a] < 0 && step[a] <= 0) || (c[a] >= g.dims[a] && step[a] >= 0)) return miss;  // gone for good
    }
    if (exit == kNoHit) return miss;
    c[e] += step[e];
    entry = exit;
    entryAxis = e;
    np[e] += step[e];
    tn[e] = (static_cast<float>(np[e]) - ol[e]) * m[e];
  }
}

Eigen::Vector3f randomUnit(std::mt19937& rng) {
  std::normal_distribution<float> n;
  for (;;) {
    Eigen::Vector3f v(n(rng), n(rng), n(rng));
    if (v.norm() > 1e-3f) return v.normalized();
  }
}

/// Random worlds: noise of a given density plus a few solid boxes, in a grid with an awkward
/// origin and voxel size; in carved worlds also unknown voxels.
std::shared_ptr<VoxelModel> randomWorld(std::mt19937& rng, bool carved) {
  std::uniform_int_distribution<int> dim(1, 28);
  const Eigen::Vector3i dims(dim(rng), dim(rng), dim(rng));
  std::uniform_real_distribution<double> off(-2.0, 2.0);
  const double size = std::uniform_real_distribution<double>(0.03, 0.3)(rng);
  auto m = std::make_shared<VoxelModel>(GridGeometry(dims, Eigen::Vector3d(off(rng), off(rng), off(rng)), size),
                                        carved ? kTransparent : kAir);
  const double density = std::vector<double>{0.0, 0.01, 0.05, 0.15, 0.4}[std::uniform_int_distribution<int>(0, 4)(rng)];
  std::uniform_real_distribution<double> u(0, 1);
  for (std::size_t i = 0; i < m->size(); ++i) {
    if (u(rng) < density) (*m)[i] = carved ? (u(rng) < 0.5 ? kCarvedHard : kUnknown) : kHard;
  }
  const int boxes = std::uniform_int_distribution<int>(0, 3)(rng);
  for (int b = 0; b < boxes; ++b) {
    Eigen::Vector3i lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::uniform_int_distribution<int>(0, dims[a] - 1)(rng);
      hi[a] = std::min(dims[a], lo[a] + std::uniform_int_distribution<int>(1, 6)(rng));
    }
    for (int z = lo.z(); z < hi.z(); ++z)
      for (int y = lo.y(); y < hi.y(); ++y)
        for (int x = lo.x(); x < hi.x(); ++x) m->at(x, y, z) = carved ? kCarvedHard : kHard;
  }
  return m;
}

TEST(VoxelScene, EqualsThePlainWalkOnRandomWorlds) {
  std::mt19937 rng(20240531);
  std::size_t rays = 0, hits = 0, mismatches = 0, onPlanes = 0, batchRays = 0, batchMismatches = 0;
  for (int world = 0; world < 300; ++world) {
    const bool carved = world % 3 == 2;
    const bool unknownBlocks = world % 2 == 0;
    auto model = randomWorld(rng, carved);
    const VoxelScene scene(model, carved ? ClassScheme::Carved : ClassScheme::Model, unknownBlocks);
    const GridGeometry& g = model->geometry();
    const Eigen::Vector3d lo = g.minCorner() - 0.3 * g.extent(), hi = g.maxCorner() + 0.3 * g.extent();
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 400; ++i) {
      Eigen::Vector3f o;
      for (int a = 0; a < 3; ++a) o[a] = static_cast<float>(lo[a] + u(rng) * (hi[a] - lo[a]));
      const int kind = i % 10;
      if (kind == 1) {  // an origin on lattice planes: crossings at t = 0 and ties
        for (int a = 0; a < 3; ++a) {
          o[a] = static_cast<float>(g.origin[a] + std::floor(u(rng) * g.dims[a]) * g.voxelSize);
        }
        ++onPlanes;
      }
      Eigen::Vector3f d = randomUnit(rng);
      if (kind == 2) d = Eigen::Vector3f::Unit(i % 3) * ((i / 3) % 2 ? 1.0f : -1.0f);         // along an axis
      if (kind == 3) d = Eigen::Vector3f(1, (i / 10) % 2 ? 1.0f : -1.0f, 0).normalized();      // diagonal in z = const
      if (kind == 4) d = Eigen::Vector3f((i / 10) % 2 ? 1.0f : -1.0f, 1, 1).normalized();      // space diagonal
      float tNear = static_cast<float>(u(rng) * (i % 4 == 0 ? 0.0 : g.extent().maxCoeff() * 0.5));
      float tFar = i % 5 == 0 ? kNoHit : tNear + static_cast<float>(u(rng) * g.extent().maxCoeff() * 2.0);
      const VoxelHit fast = scene.castRay(o, d, tNear, tFar);
      const VoxelHit ref = referenceWalk(*model, carved ? ClassScheme::Carved : ClassScheme::Model, unknownBlocks, o, d, tNear, tFar);
      ++rays;
      hits += ref.hit;
      const bool same = fast.hit == ref.hit && fast.voxel == ref.voxel &&
                        (!ref.hit || (fast.distance == ref.distance && fast.normal == ref.normal));
      if (!same) {
        ++mismatches;
        if (mismatches <= 5) {
          ADD_FAILURE() << "world " << world << " (" << g.describe() << ") ray " << i << " o=(" << o.transpose()
                        << ") d=(" << d.transpose() << ") tNear=" << tNear << " tFar=" << tFar << ": fast hit=" << fast.hit
                        << " t=" << fast.distance << " voxel=(" << fast.voxel.transpose() << ") n=(" << fast.normal.transpose()
                        << "), reference hit=" << ref.hit << " t=" << ref.distance << " voxel=(" << ref.voxel.transpose()
                        << ") n=(" << ref.normal.transpose() << ")";
        }
      }
    }
    // A batch from one origin (intersect, as the simulator casts), against the reference.
    Eigen::Vector3f o;
    for (int a = 0; a < 3; ++a) o[a] = static_cast<float>(lo[a] + u(rng) * (hi[a] - lo[a]));
    if (world % 4 == 0) o = g.center(g.dims / 2).cast<float>();  // surely inside
    std::vector<Eigen::Vector3f> dirs(300);
    for (auto& d : dirs) d = randomUnit(rng);
    RayBatch batch;
    batch.origin = o;
    batch.directions = dirs.data();
    batch.count = dirs.size();
    batch.tNear = world % 2 ? 0.0f : static_cast<float>(0.2 * g.extent().minCoeff());
    batch.tFar = world % 3 ? std::numeric_limits<float>::infinity() : static_cast<float>(g.extent().maxCoeff());
    RayHits bh;
    scene.intersect(batch, bh, true, 2);
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const VoxelHit ref = referenceWalk(*model, carved ? ClassScheme::Carved : ClassScheme::Model, unknownBlocks, o,
                                         dirs[i], batch.tNear, batch.tFar);
      ++batchRays;
      if (bh.distance[i] != ref.distance || (ref.hit && bh.normal[i] != ref.normal)) ++batchMismatches;
    }
  }
  EXPECT_EQ(mismatches, 0u) << "of " << rays << " rays";
  EXPECT_EQ(batchMismatches, 0u) << "of " << batchRays << " rays in batches";
  EXPECT_GT(hits, rays / 10);     // the worlds are not trivially empty...
  EXPECT_LT(hits, rays * 9 / 10);  // ...nor trivially full
  EXPECT_GT(onPlanes, 1000u);
}

TEST(VoxelScene, BatchEqualsSingleRaysForAnyThreadCount) {
  std::mt19937 rng(7);
  auto model = test::buildingModel(3);
  const VoxelScene scene(model, ClassScheme::Model);
  std::vector<Eigen::Vector3f> dirs(50000);
  for (auto& d : dirs) d = randomUnit(rng);
  RayBatch batch;
  batch.origin = Eigen::Vector3f(2.3f, 2.9f, 1.55f);
  batch.directions = dirs.data();
  batch.count = dirs.size();
  batch.tNear = 0.3f;
  batch.tFar = 30.0f;
  RayHits h1, h2, h3;
  scene.intersect(batch, h1, true, 1);
  scene.intersect(batch, h2, true, 2);
  scene.intersect(batch, h3, false, 3);
  ASSERT_EQ(h1.distance.size(), dirs.size());
  EXPECT_TRUE(h3.normal.empty());
  std::size_t hitCount = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const VoxelHit s = scene.castRay(batch.origin, dirs[i], batch.tNear, batch.tFar);
    ASSERT_EQ(h1.distance[i], s.distance);
    ASSERT_EQ(h2.distance[i], s.distance);
    ASSERT_EQ(h3.distance[i], s.distance);
    ASSERT_EQ(h1.normal[i], s.normal);
    ASSERT_EQ(h2.normal[i], s.normal);
    hitCount += s.hit;
  }
  EXPECT_GT(hitCount, dirs.size() * 9 / 10);  // a closed building but for windows, a door and a skylight
}

TEST(VoxelScene, BoxRoomDistancesAreTheEntryDistancesOfTheWalls) {
  // The room's faces lie on voxel boundaries, so the entry distance of the first wall voxel is
  // the analytic distance to the wall (up to float rounding of the crossing times).
  auto model = test::boxRoomModel();
  const VoxelScene scene(model, ClassScheme::Model);
  std::mt19937 rng(11);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(2.1, 1.7, 1.3), Eigen::Vector3d(0.4, 3.55, 2.8), Eigen::Vector3d(5.9, 0.05, 0.12)}) {
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
      const Eigen::Vector3f d = randomUnit(rng);
      const VoxelHit h = scene.castRay(p.cast<float>(), d, 0.0f, kNoHit);
      ASSERT_TRUE(h.hit);
      const double expected = test::roomDistance(p.cast<float>().cast<double>(), d.cast<double>());
      worst = std::max(worst, std::abs(h.distance - expected));
      // The hit voxel is a wall voxel touching the room, and the normal faces into the room.
      const Eigen::Vector3d q = p + expected * d.cast<double>();
      const Eigen::Vector3i v = h.voxel;
      EXPECT_TRUE(v.x() == 1 || v.x() == 122 || v.y() == 1 || v.y() == 82 || v.z() == 1 || v.z() == 62) << v.transpose();
      const Eigen::Vector3d c = model->geometry().center(v);
      EXPECT_LE((c - q).cwiseAbs().maxCoeff(), 0.05 + 1e-4);
      EXPECT_LT(h.normal.dot(d), 0.0f);
      EXPECT_EQ(h.normal.cwiseAbs().sum(), 1.0f);  // axis-aligned
    }
    EXPECT_LT(worst, 1e-4) << "station " << p.transpose();
  }
}

TEST(VoxelScene, NormalsAreTheFacesOfTheEnteredVoxels) {
  auto model = test::boxRoomModel();
  const VoxelScene scene(model, ClassScheme::Model);
  const Eigen::Vector3f p(3.0f, 2.0f, 1.5f);
  EXPECT_EQ(scene.castRay(p, Eigen::Vector3f(0, 0, -1), 0, kNoHit).normal, Eigen::Vector3f(0, 0, 1));   // floor
  EXPECT_EQ(scene.castRay(p, Eigen::Vector3f(0, 0, 1), 0, kNoHit).normal, Eigen::Vector3f(0, 0, -1));   // ceiling
  EXPECT_EQ(scene.castRay(p, Eigen::Vector3f(1, 0, 0), 0, kNoHit).normal, Eigen::Vector3f(-1, 0, 0));   // east wall
  const VoxelHit west = scene.castRay(p, Eigen::Vector3f(-1, 0, 0), 0, kNoHit);
  EXPECT_EQ(west.normal, Eigen::Vector3f(1, 0, 0));
  EXPECT_FLOAT_EQ(west.distance, 3.0f);
  EXPECT_EQ(west.voxel, Eigen::Vector3i(1, 42, 32));
  // A steep beam to the floor enters through the floor's top face.
  EXPECT_EQ(scene.castRay(p, Eigen::Vector3f(0.3f, 0.2f, -0.9f).normalized(), 0, kNoHit).normal, Eigen::Vector3f(0, 0, 1));
}

TEST(VoxelScene, RangeLimitsAndStartingInsideAWall) {
  auto model = test::boxRoomModel();
  const VoxelScene scene(model, ClassScheme::Model);
  const Eigen::Vector3f p(3.0f, 2.0f, 1.5f), east(1, 0, 0);
  EXPECT_FLOAT_EQ(scene.castRay(p, east, 0.0f, 3.0f).distance, 3.0f);  // entered exactly at tFar: a hit
  EXPECT_FALSE(scene.castRay(p, east, 0.0f, 2.99f).hit);
  // From inside the east wall (x = 6.02): the beam hits at tNear; the normal is -d there.
  const VoxelHit inside = scene.castRay(Eigen::Vector3f(6.02f, 2.0f, 1.5f), -east, 0.0f, kNoHit);
  EXPECT_TRUE(inside.hit);
  EXPECT_EQ(inside.distance, 0.0f);
  EXPECT_EQ(inside.normal, east);
  // tNear past the inner face, inside the wall: hit at tNear.
  const VoxelHit late = scene.castRay(p, east, 3.04f, kNoHit);
  EXPECT_EQ(late.distance, 3.04f);
  EXPECT_EQ(late.voxel, Eigen::Vector3i(122, 42, 32));
  // tNear beyond the wall and the grid: nothing.
  EXPECT_FALSE(scene.castRay(p, east, 3.2f, kNoHit).hit);
  // From outside the grid the outer face is hit where the beam enters the grid.
  const VoxelHit outside = scene.castRay(Eigen::Vector3f(10.0f, 2.0f, 1.5f), -east, 0.0f, kNoHit);
  EXPECT_TRUE(outside.hit);
  EXPECT_NEAR(outside.distance, 10.0f - 6.1f, 1e-5f);
  EXPECT_EQ(outside.voxel, Eigen::Vector3i(123, 42, 32));
  EXPECT_EQ(outside.normal, east);
}

TEST(VoxelScene, CarvedModelsBlockOnUnknownUnlessTold) {
  const GridGeometry g(Eigen::Vector3i(40, 5, 5), Eigen::Vector3d(0, 0, 0), 0.1);
  auto m = std::make_shared<VoxelModel>(g, kTransparent);
  m->at(10, 2, 2) = kUnknown;
  m->at(30, 2, 2) = kCarvedHard;
  const Eigen::Vector3f o(0.05f, 0.25f, 0.25f), d(1, 0, 0);
  EXPECT_NEAR(VoxelScene(m, ClassScheme::Carved, true).castRay(o, d, 0, kNoHit).distance, 0.95f, 1e-6f);
  EXPECT_NEAR(VoxelScene(m, ClassScheme::Carved, false).castRay(o, d, 0, kNoHit).distance, 2.95f, 1e-6f);
  // Read as a model (0 air, 1 hard), transparent (1) is hard: the beam starts in a hard voxel.
  EXPECT_EQ(VoxelScene(m, ClassScheme::Model).castRay(o, d, 0, kNoHit).distance, 0.0f);
}

TEST(VoxelScene, EmptyRadiusIsTheChessboardDistanceToTheNearestBlockingVoxel) {
  std::mt19937 rng(5);
  auto model = std::make_shared<VoxelModel>(GridGeometry(Eigen::Vector3i(17, 13, 11), Eigen::Vector3d(0, 0, 0), 0.1), kAir);
  for (int i = 0; i < 12; ++i) {
    model->at(std::uniform_int_distribution<int>(0, 16)(rng), std::uniform_int_distribution<int>(0, 12)(rng),
              std::uniform_int_distribution<int>(0, 10)(rng)) = kHard;
  }
  const VoxelScene scene(model, ClassScheme::Model);
  const GridGeometry& g = model->geometry();
  std::vector<Eigen::Vector3i> hard;
  for (std::size_t i = 0; i < model->size(); ++i) {
    if ((*model)[i] == kHard) hard.push_back(g.coords(i));
  }
  for (std::size_t i = 0; i < model->size(); ++i) {
    const Eigen::Vector3i v = g.coords(i);
    int best = 255;
    for (const Eigen::Vector3i& h : hard) best = std::min(best, (h - v).cwiseAbs().maxCoeff());
    ASSERT_EQ(scene.emptyRadius(v.x(), v.y(), v.z()), best) << v.transpose();
  }
  // Without blocking voxels every radius saturates.
  const VoxelScene empty(std::make_shared<VoxelModel>(GridGeometry(Eigen::Vector3i(4, 3, 2), Eigen::Vector3d(0, 0, 0), 1.0), kAir),
                         ClassScheme::Model);
  EXPECT_EQ(empty.emptyRadius(1, 1, 1), 255);
}

TEST(VoxelScene, RejectsMisuse) {
  EXPECT_THROW(VoxelScene(nullptr, ClassScheme::Model), std::invalid_argument);
  EXPECT_THROW(VoxelScene(std::make_shared<VoxelModel>(), ClassScheme::Model), std::invalid_argument);
  const VoxelScene scene(test::boxRoomModel(), ClassScheme::Model);
  RayBatch batch;
  batch.count = 3;
  RayHits hits;
  EXPECT_THROW(scene.intersect(batch, hits, false, 1), std::invalid_argument);
  const Eigen::Vector3f d(1, 0, 0);
  batch.directions = &d;
  batch.count = 1;
  batch.tNear = -1.0f;
  EXPECT_THROW(scene.intersect(batch, hits, false, 1), std::invalid_argument);
  EXPECT_THROW((void)scene.castRay(Eigen::Vector3f(NAN, 0, 0), d, 0, 1), std::invalid_argument);
  try {
    scene.intersect(batch, hits, false, 1);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("VoxelScene"), std::string::npos);
  }
}

}  // namespace
}  // namespace voxnav
