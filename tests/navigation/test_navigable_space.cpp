#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <voxnav/navigation/navigable_space.h>

#include "reference.h"

using namespace voxnav;
using voxnav::reference::referenceFloorCandidates;

namespace {

constexpr double kVoxel = 0.05;  // 5 cm voxels: the pedestrian's kernel is the paper's (test_actor.cpp)
using Mode = NavigableSpace::Mode;

/// A world built from boxes, in voxel indices; boxes are half-open [x0, x1) x [y0, y1) x [z0, z1)
/// and clipped to the grid.
struct World {
  std::shared_ptr<VoxelModel> model;
  ClassScheme scheme = ClassScheme::Model;

  World(int nx, int ny, int nz, ClassScheme s = ClassScheme::Model)
      : model(std::make_shared<VoxelModel>(GridGeometry({nx, ny, nz}, {0, 0, 0}, kVoxel),
                                           s == ClassScheme::Model ? kAir : kTransparent)),
        scheme(s) {}

  World& box(int x0, int y0, int z0, int x1, int y1, int z1, std::uint8_t v) {
    const Eigen::Vector3i d = model->dims();
    for (int z = std::max(0, z0); z < std::min(d.z(), z1); ++z)
      for (int y = std::max(0, y0); y < std::min(d.y(), y1); ++y)
        for (int x = std::max(0, x0); x < std::min(d.x(), x1); ++x) model->at(x, y, z) = v;
    return *this;
  }
  /// A hard box in the world's scheme.
  World& hard(int x0, int y0, int z0, int x1, int y1, int z1) {
    return box(x0, y0, z0, x1, y1, z1, scheme == ClassScheme::Model ? kHard : kCarvedHard);
  }
  /// Air (Model) or transparent (Carved).
  World& clear(int x0, int y0, int z0, int x1, int y1, int z1) {
    return box(x0, y0, z0, x1, y1, z1, scheme == ClassScheme::Model ? kAir : kTransparent);
  }
  /// A hard slab whose top voxel is at z, over the whole grid.
  World& slab(int z) { return hard(0, 0, z, model->dims().x(), model->dims().y(), z + 1); }
};

/// Runs NavigableSpace (pedestrian, Actor mode, Face6, keep the largest unless `configure` says otherwise).
template <typename Configure>
NavigableSpaceResult navigate(const World& w, Configure&& configure) {
  NavigableSpace nav;
  nav.setInputGrid(w.model, w.scheme);
  configure(nav);
  NavigableSpaceResult r;
  nav.compute(r);
  return r;
}
NavigableSpaceResult navigate(const World& w) {
  return navigate(w, [](NavigableSpace&) {});
}

const ActorKernel& pedestrianKernel() {
  static const ActorKernel k = ActorKernel::of(Actor::pedestrian(), kVoxel);
  return k;
}

std::vector<Eigen::Vector3i> candidatesOf(const World& w, Mode mode = Mode::Actor) {
  return findFloorCandidates(*w.model, w.scheme, pedestrianKernel(), mode);
}

bool isCandidate(const std::vector<Eigen::Vector3i>& c, int x, int y, int z) {
  return std::find(c.begin(), c.end(), Eigen::Vector3i(x, y, z)) != c.end();
}

std::size_t countAtZ(const std::vector<Eigen::Vector3i>& c, int z) {
  return static_cast<std::size_t>(std::count_if(c.begin(), c.end(), [z](const Eigen::Vector3i& v) { return v.z() == z; }));
}

std::uint8_t label(NavLabel l) { return static_cast<std::uint8_t>(l); }

/// "a - b: ... ; b - a: ..." listing up to a few voxels of each difference (empty when equal).
std::string describeDifference(std::vector<Eigen::Vector3i> a, std::vector<Eigen::Vector3i> b) {
  auto less = [](const Eigen::Vector3i& p, const Eigen::Vector3i& q) {
    return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
  };
  std::sort(a.begin(), a.end(), less);
  std::sort(b.begin(), b.end(), less);
  std::vector<Eigen::Vector3i> ab, ba;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(ab), less);
  std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(ba), less);
  if (ab.empty() && ba.empty()) return "";
  std::ostringstream s;
  auto list = [&](const char* what, const std::vector<Eigen::Vector3i>& v) {
    s << what << " (" << v.size() << "):";
    for (std::size_t i = 0; i < std::min<std::size_t>(v.size(), 8); ++i) s << " (" << v[i].transpose() << ")";
    s << "; ";
  };
  list("only in findFloorCandidates", ab);
  list("only in the reference", ba);
  return s.str();
}

/// A random indoor-like world of 40 x 40 x 60 voxels: slabs, walls, pillars, steps and tables;
/// in the Carved scheme, air is transparent and random voxels and boxes are unknown.
World randomWorld(unsigned seed, ClassScheme scheme) {
  std::mt19937 rng(seed);
  auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const int n = 40, nz = 60;
  World w(n, n, nz, scheme);
  if (uni(0, 4) > 0) w.hard(uni(-5, 5), uni(-5, 5), 0, uni(30, 45), uni(30, 45), uni(1, 2));  // ground
  for (int i = uni(0, 2); i > 0; --i) {                                                         // slabs (storeys, ceilings)
    const int z = uni(8, 55);
    w.hard(uni(-5, 20), uni(-5, 20), z, uni(20, 45), uni(20, 45), z + uni(1, 2));
  }
  for (int i = uni(1, 4); i > 0; --i) {  // walls, along x or y
    const int t = uni(1, 3), a = uni(0, 39), b0 = uni(-5, 25), len = uni(8, 40), z0 = uni(0, 10), z1 = uni(10, 61);
    if (uni(0, 1)) w.hard(a, b0, z0, a + t, b0 + len, z1);
    else w.hard(b0, a, z0, b0 + len, a + t, z1);
  }
  for (int i = uni(1, 5); i > 0; --i) {  // pillars
    const int s = uni(1, 3), x = uni(0, 39), y = uni(0, 39);
    w.hard(x, y, uni(0, 30), x + s, y + s, uni(30, 61));
  }
  for (int i = uni(1, 5); i > 0; --i) {  // steps and platforms standing on the ground
    const int x = uni(0, 35), y = uni(0, 35);
    w.hard(x, y, 1, x + uni(3, 15), y + uni(3, 15), 1 + uni(1, 8));
  }
  for (int i = uni(0, 2); i > 0; --i) {  // tables: a top on four legs
    const int x = uni(0, 30), y = uni(0, 30), sx = uni(4, 12), sy = uni(4, 12), z = uni(8, 20);
    w.hard(x, y, z, x + sx, y + sy, z + 1);
    for (int lx : {x, x + sx - 1})
      for (int ly : {y, y + sy - 1}) w.hard(lx, ly, 1, lx + 1, ly + 1, z);
  }
  for (int i = uni(0, 4); i > 0; --i) {  // shelves and beams: small boxes floating low above the ground
    const int x = uni(0, 38), y = uni(0, 38), z = uni(2, 12);
    w.hard(x, y, z, x + uni(1, 4), y + uni(1, 4), z + uni(1, 2));
  }
  if (uni(0, 3) == 0) w.clear(uni(0, 30), uni(0, 30), 0, uni(10, 40), uni(10, 40), 1);  // a hole in the ground
  if (scheme == ClassScheme::Carved) {
    std::bernoulli_distribution unknown(0.0002);
    for (std::size_t i = 0; i < w.model->size(); ++i) {
      if ((*w.model)[i] == kTransparent && unknown(rng)) (*w.model)[i] = kUnknown;
    }
    for (int i = uni(0, 2); i > 0; --i) {  // an unobserved region
      const int x = uni(0, 35), y = uni(0, 35), z = uni(0, 50);
      w.box(x, y, z, x + uni(1, 8), y + uni(1, 8), z + uni(1, 8), kUnknown);
    }
  }
  return w;
}

/// Compares findFloorCandidates with the direct convolution on `seeds` random worlds.
void expectCandidatesMatchReference(ClassScheme scheme, Mode mode, unsigned seeds) {
  std::size_t candidates = 0, floors = 0;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    const World w = randomWorld(seed * 7919u + (scheme == ClassScheme::Carved ? 1u : 0u), scheme);
    const auto fast = findFloorCandidates(*w.model, scheme, pedestrianKernel(), mode);
    const auto ref = referenceFloorCandidates(*w.model, scheme, pedestrianKernel(), mode);
    EXPECT_EQ(describeDifference(fast, ref), "") << "seed " << seed;
    EXPECT_EQ(fast, ref) << "seed " << seed << ": same set, but not in the documented order (column, then z)";
    candidates += ref.size();
    for (std::uint8_t v : w.model->values()) floors += isHard(v, scheme) ? 1 : 0;
  }
  // The worlds must exercise both outcomes: many candidates, and many hard voxels that are not.
  EXPECT_GT(candidates, 100u * seeds);
  EXPECT_GT(floors, 2 * candidates);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Floor candidates against the direct 3D convolution.

TEST(NavigableSpace, FloorCandidatesEqualTheDirectConvolutionInModels) {
  expectCandidatesMatchReference(ClassScheme::Model, Mode::Actor, 12);
}

TEST(NavigableSpace, FloorCandidatesEqualTheDirectConvolutionInCarvedModels) {
  expectCandidatesMatchReference(ClassScheme::Carved, Mode::Actor, 12);
}

TEST(NavigableSpace, AirLayerCandidatesEqualTheReferenceInModelsAndCarvedModels) {
  expectCandidatesMatchReference(ClassScheme::Model, Mode::AirLayer, 12);
  expectCandidatesMatchReference(ClassScheme::Carved, Mode::AirLayer, 12);
}

TEST(NavigableSpace, FloorCandidatesEqualTheDirectConvolutionForOtherActorsAndVoxelSizes) {
  std::vector<Actor> actors;
  for (const std::string& name : Actor::presetNames()) actors.push_back(Actor::preset(name));
  actors.push_back({1.80, 0.20, 0.0, 0.30, "no step"});     // stick 0: the cylinder starts right above the floor
  actors.push_back({1.00, 0.0, 0.25, 0.30, "no clearance"});  // disk of one voxel
  for (const Actor& actor : actors) {
    const std::string& name = actor.name;
    for (double size : {0.05, 0.10}) {
      const ActorKernel k = ActorKernel::of(actor, size);
      for (unsigned seed = 1; seed <= 3; ++seed) {
        for (ClassScheme scheme : {ClassScheme::Model, ClassScheme::Carved}) {
          World w = randomWorld(seed * 31u + 5u, scheme);
          VoxelModel m(GridGeometry(w.model->dims(), {0, 0, 0}, size));
          m.values() = w.model->values();
          const auto fast = findFloorCandidates(m, scheme, k, Mode::Actor);
          const auto ref = referenceFloorCandidates(m, scheme, k, Mode::Actor);
          EXPECT_EQ(fast, ref) << name << " at " << size << " m, seed " << seed << ": " << describeDifference(fast, ref);
        }
      }
    }
  }
}

TEST(NavigableSpace, ComputeCountsTheReferenceCandidates) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const World w = randomWorld(seed, ClassScheme::Model);
    const auto ref = referenceFloorCandidates(*w.model, w.scheme, pedestrianKernel(), Mode::Actor);
    const NavigableSpaceResult r = navigate(w, [](NavigableSpace& n) { n.keepAllAbove(0.0); });
    EXPECT_EQ(r.candidates, ref.size()) << "seed " << seed;
    // Every navigable floor voxel is a candidate.
    for (const Eigen::Vector3i& v : r.floor()) EXPECT_TRUE(isCandidate(ref, v.x(), v.y(), v.z())) << v.transpose();
  }
}

// ---------------------------------------------------------------------------------------------
// Headroom, steps and passages: one voxel each side of the limit.

TEST(NavigableSpace, FloorWithThirtySixVoxelsOfHeadroomIsNavigable) {
  // Floor at z = 0, a ceiling from z = 37 to the grid's top: air z = 1..36 (1.80 m).
  World w(30, 30, 45);
  w.slab(0).hard(0, 0, 37, 30, 30, 45);
  const NavigableSpaceResult r = navigate(w);
  EXPECT_EQ(countAtZ(candidatesOf(w), 0), 900u);
  EXPECT_EQ(r.floorVoxels, 900u);  // the whole floor; the ceiling's top (grid top) has no layer
  EXPECT_TRUE(r.isFloor(15, 15, 0));
  EXPECT_TRUE(r.isFloor(0, 0, 0));
}

TEST(NavigableSpace, FloorWithThirtyFiveVoxelsOfHeadroomIsNot) {
  World w(30, 30, 45);
  w.slab(0).hard(0, 0, 36, 30, 30, 45);  // air z = 1..35 (1.75 m)
  const NavigableSpaceResult r = navigate(w);
  EXPECT_EQ(countAtZ(candidatesOf(w), 0), 0u);
  EXPECT_EQ(r.floorVoxels, 0u);
  EXPECT_FALSE(r.isFloor(15, 15, 0));
}

TEST(NavigableSpace, SingleVoxelAtHeadHeightRemovesTheFloorDiskUnderIt) {
  // A voxel 36 voxels above the floor is the top of the cylinder: it removes the 69 floor voxels
  // of the disk around it; 37 voxels above it is above the actor and removes nothing.
  World low(30, 30, 50);
  low.slab(0).hard(15, 15, 36, 16, 16, 37);
  const auto c = candidatesOf(low);
  EXPECT_EQ(countAtZ(c, 0), 900u - 69u);
  EXPECT_FALSE(isCandidate(c, 15, 15, 0));
  EXPECT_FALSE(isCandidate(c, 19, 15, 0));  // dx = 4
  EXPECT_TRUE(isCandidate(c, 20, 15, 0));   // dx = 5
  EXPECT_FALSE(isCandidate(c, 18, 18, 0));  // 9 + 9 <= 20.25
  EXPECT_TRUE(isCandidate(c, 19, 18, 0));   // 16 + 9 > 20.25
  World high(30, 30, 50);
  high.slab(0).hard(15, 15, 37, 16, 16, 38);
  EXPECT_EQ(countAtZ(candidatesOf(high), 0), 900u);
}

TEST(NavigableSpace, StickTestsOnlyTheAxisUpToTheStepHeight) {
  // A voxel 5 voxels (the stick) above the floor blocks only the floor voxel under it; 6 voxels
  // above, it is in the cylinder and blocks the whole disk of 69.
  World stick(30, 30, 50);
  stick.slab(0).hard(15, 15, 5, 16, 16, 6);
  const auto s = candidatesOf(stick);
  EXPECT_EQ(countAtZ(s, 0), 900u - 1u);
  EXPECT_FALSE(isCandidate(s, 15, 15, 0));
  EXPECT_TRUE(isCandidate(s, 16, 15, 0));
  World cylinder(30, 30, 50);
  cylinder.slab(0).hard(15, 15, 6, 16, 16, 7);
  EXPECT_EQ(countAtZ(candidatesOf(cylinder), 0), 900u - 69u);
}

TEST(NavigableSpace, StepOfTwentyFiveCentimetresIsClimbable) {
  // Lower floor x < 40 at z = 0; a platform x >= 40 whose top is 5 voxels higher.
  World w(60, 30, 50);
  w.slab(0).hard(40, 0, 0, 60, 30, 6);
  const NavigableSpaceResult r = navigate(w);
  ASSERT_EQ(r.components.size(), 1u);
  EXPECT_EQ(r.floorVoxels, 40u * 30u + 20u * 30u);  // the riser is beside the stick: every floor voxel
  EXPECT_TRUE(r.isFloor(10, 15, 0));
  EXPECT_TRUE(r.isFloor(39, 15, 0));  // next to the riser
  EXPECT_TRUE(r.isFloor(50, 15, 5));
}

TEST(NavigableSpace, StepOfThirtyCentimetresIsNot) {
  World w(60, 30, 50);
  w.slab(0).hard(40, 0, 0, 60, 30, 7);  // top 6 voxels higher
  const NavigableSpaceResult r = navigate(w);
  ASSERT_EQ(r.components.size(), 2u);
  // The riser enters the cylinder: the lower floor within 4 voxels of it is not a candidate.
  EXPECT_EQ(r.components[0].floorVoxels, 36u * 30u);
  EXPECT_EQ(r.components[1].floorVoxels, 20u * 30u);
  EXPECT_TRUE(r.components[0].kept);
  EXPECT_FALSE(r.components[1].kept);
  EXPECT_EQ(r.floorVoxels, 36u * 30u);
  EXPECT_TRUE(r.isFloor(35, 15, 0));
  EXPECT_FALSE(r.isFloor(36, 15, 0));
  EXPECT_FALSE(r.isFloor(50, 15, 6));
  const DenseGrid<std::uint8_t> labels = r.labels();
  EXPECT_EQ(labels.at(50, 15, 6), label(NavLabel::RejectedFloor));
  EXPECT_EQ(labels.at(50, 15, 7), label(NavLabel::RejectedLayer));
  EXPECT_EQ(labels.count(label(NavLabel::RejectedFloor)), 600u);
}

namespace {

/// Two rooms (x < 35 and x >= 45) separated by a 10-voxel (0.5 m) thick wall with a door of
/// `width` free voxels (y = 16 .. 16 + width - 1): a corridor 0.5 m long.
World twoRoomsWithCorridor(int width) {
  World w(75, 40, 45);
  w.slab(0).hard(35, 0, 1, 45, 40, 45).clear(35, 16, 1, 45, 16 + width, 45);
  return w;
}

}  // namespace

TEST(NavigableSpace, PassageOfNineVoxelsJoinsTwoRooms) {
  const NavigableSpaceResult r = navigate(twoRoomsWithCorridor(9));
  ASSERT_EQ(r.components.size(), 1u);
  EXPECT_TRUE(r.isFloor(10, 20, 0));
  EXPECT_TRUE(r.isFloor(60, 20, 0));
  // Only the corridor's centre line fits the 9-voxel disk.
  for (int x = 35; x < 45; ++x) {
    EXPECT_TRUE(r.isFloor(x, 20, 0)) << x;
    EXPECT_FALSE(r.isFloor(x, 19, 0)) << x;
    EXPECT_FALSE(r.isFloor(x, 21, 0)) << x;
  }
}

TEST(NavigableSpace, PassageOfEightVoxelsDoesNot) {
  const NavigableSpaceResult r = navigate(twoRoomsWithCorridor(8));
  ASSERT_EQ(r.components.size(), 2u);
  EXPECT_TRUE(r.isFloor(10, 20, 0));   // the larger room is kept
  EXPECT_FALSE(r.isFloor(60, 20, 0));  // the smaller one is not
  for (int x = 35; x < 45; ++x) {
    for (int y = 16; y < 24; ++y) EXPECT_FALSE(r.isFloor(x, y, 0)) << x << "," << y;
  }
  EXPECT_EQ(r.labels().at(60, 20, 0), label(NavLabel::RejectedFloor));
}

// ---------------------------------------------------------------------------------------------
// Stairs, furniture, sills and storeys.

namespace {

/// A two-storey world of 100 x 30 x 80 voxels: the ground slab at z = 0 everywhere; an upper
/// storey slab at z = 40 (2.0 m higher) over x >= 74; between them, optionally, a staircase of 9
/// steps of 0.20 m rise and 0.30 m tread (step k = 1..9: x in [14 + 6k, 20 + 6k), y in [10, 20),
/// solid from z = 1 to its top z = 4k), the 10th rise onto the upper slab.
World twoStoreys(bool stairs) {
  World w(100, 30, 80);
  w.slab(0).hard(74, 0, 40, 100, 30, 41);
  if (stairs) {
    for (int k = 1; k <= 9; ++k) w.hard(14 + 6 * k, 10, 1, 20 + 6 * k, 20, 4 * k + 1);
  }
  return w;
}

// Floor voxels the geometry implies for twoStoreys(true):
//  - upper storey: 26 x 30 = 780 (nothing above it);
//  - treads: 9 x 6 x 10 = 540 (the riser ahead is within the stick; the one after it is 7+ voxels away);
//  - ground: 100 x 30 = 3000 minus the columns under step 1 not otherwise blocked (x = 20, 21;
//    20 voxels) minus the steps 2..9 footprint [26, 74) x [10, 20) dilated by the disk (their voxels
//    at z >= 6 are in the cylinder): rows 10..19: 56 each (560), rows at distance 1, 2, 3, 4 from it:
//    2 x (56 + 56 + 54 + 52) = 436; 3000 - 20 - 996 = 1984.
constexpr std::size_t kUpper = 780, kTreads = 540, kGround = 1984;

}  // namespace

TEST(NavigableSpace, StairsOfTwentyCentimetreRisesJoinTwoStoreys) {
  const World w = twoStoreys(true);
  const NavigableSpaceResult r = navigate(w);
  ASSERT_EQ(r.components.size(), 1u);
  EXPECT_EQ(r.floorVoxels, kGround + kTreads + kUpper);
  EXPECT_EQ(r.candidates, kGround + kTreads + kUpper);
  EXPECT_TRUE(r.isFloor(5, 15, 0));
  EXPECT_TRUE(r.isFloor(90, 15, 40));
  for (int k = 1; k <= 9; ++k) {
    EXPECT_TRUE(r.isFloor(17 + 6 * k, 15, 4 * k)) << "step " << k;
    EXPECT_TRUE(r.isFloor(14 + 6 * k, 10, 4 * k)) << "step " << k;  // a corner of the tread
  }
}

TEST(NavigableSpace, UpperStoreyWithoutStairsIsASeparateComponent) {
  const NavigableSpaceResult r = navigate(twoStoreys(false));
  ASSERT_EQ(r.components.size(), 2u);
  EXPECT_EQ(r.components[0].floorVoxels, 3000u);  // the ground, now unobstructed, is the largest
  EXPECT_EQ(r.components[1].floorVoxels, kUpper);
  EXPECT_EQ(r.floorVoxels, 3000u);
  EXPECT_TRUE(r.isFloor(5, 15, 0));
  EXPECT_FALSE(r.isFloor(90, 15, 40));
  EXPECT_EQ(r.labels().at(90, 15, 40), label(NavLabel::RejectedFloor));
}

TEST(NavigableSpace, TableTopAndWindowSillAreCandidatesButRejected) {
  // A room x < 52 with a ceiling from z = 55 up; a table top 20 x 20 at z = 15 (0.80 m) on four
  // legs, with air z = 16..54 above it; an outer wall x in [52, 56) with a window y in [20, 40),
  // z in [19, 55): its sill's top is at z = 18, with exactly 36 voxels of air above it.
  World w(60, 60, 60);
  w.hard(0, 0, 0, 52, 60, 1);      // floor
  w.hard(0, 0, 55, 52, 60, 60);    // ceiling (its top is the grid's top: no layer)
  w.hard(52, 0, 1, 56, 60, 60);    // wall
  w.clear(52, 20, 19, 56, 40, 55);  // window
  w.hard(20, 20, 15, 40, 40, 16);  // table top
  for (int x : {20, 39})
    for (int y : {20, 39}) w.hard(x, y, 1, x + 1, y + 1, 15);
  const auto c = candidatesOf(w);
  EXPECT_TRUE(isCandidate(c, 30, 30, 15));
  EXPECT_EQ(countAtZ(c, 15), 400u);  // the whole table top
  EXPECT_TRUE(isCandidate(c, 54, 30, 18));
  EXPECT_EQ(countAtZ(c, 18), 4u * 12u);  // sill voxels at least 5 voxels from the window's sides: y in [24, 36)

  const NavigableSpaceResult r = navigate(w);
  ASSERT_EQ(r.components.size(), 3u);
  // The floor: x < 48 (4 voxels from the wall), minus the table's footprint dilated by the disk:
  // rows 20..39: 28 each (560); rows 1, 2, 3, 4 away: 2 x (28 + 28 + 26 + 24) = 212.
  EXPECT_EQ(r.floorVoxels, 48u * 60u - 772u);
  EXPECT_EQ(r.components[1].floorVoxels, 400u);
  EXPECT_EQ(r.components[2].floorVoxels, 48u);
  const DenseGrid<std::uint8_t> labels = r.labels();
  EXPECT_EQ(labels.at(5, 5, 0), label(NavLabel::Floor));
  EXPECT_EQ(labels.at(30, 30, 15), label(NavLabel::RejectedFloor));
  EXPECT_EQ(labels.at(30, 30, 16), label(NavLabel::RejectedLayer));
  EXPECT_EQ(labels.at(54, 30, 18), label(NavLabel::RejectedFloor));
  EXPECT_EQ(labels.at(54, 30, 19), label(NavLabel::RejectedLayer));
  EXPECT_EQ(labels.at(30, 30, 0), label(NavLabel::None));  // under the table
  EXPECT_EQ(labels.count(label(NavLabel::RejectedFloor)), 448u);
}

TEST(NavigableSpace, StoreysListsEachFloorLevelAndTheStairsTogether) {
  const NavigableSpaceResult r = navigate(twoStoreys(true));
  const std::vector<StoreyArea> s = r.storeys();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NEAR(s[0].floorZ, 0.05, 1e-9);  // top of the ground slab
  EXPECT_EQ(s[0].voxels, kGround);
  EXPECT_NEAR(s[0].area, kGround * kVoxel * kVoxel, 1e-9);
  EXPECT_NEAR(s[1].floorZ, 2.05, 1e-9);
  EXPECT_EQ(s[1].voxels, kUpper);
  EXPECT_NEAR(s[1].area, 1.95, 1e-9);
  EXPECT_TRUE(std::isnan(s[2].floorZ));  // the 9 treads, each 60 voxels < 5% of 3304
  EXPECT_EQ(s[2].voxels, kTreads);
  EXPECT_NEAR(s[2].area, 1.35, 1e-9);
  // With a share small enough, the treads (4 voxels apart) are storeys too, but each within the
  // pedestrian's 5-voxel step of a larger level joins it: the ground takes tread 1 and the upper
  // floor tread 9; treads 2+3, 4+5, 6+7 and 8 are taken largest (here: lowest) first: 6 storeys.
  EXPECT_EQ(r.storeys(0.01).size(), 6u);
}

TEST(NavigableSpace, StoreysMergeFloorLevelsWithinTheActorsStep) {
  // One floor at three heights a voxel apart (a scanned floor): 20, 30 and 10 columns wide, its
  // tops at z = 1, 0 and 2. Each holds more than 5 % of the floor, and all lie within the
  // pedestrian's 5-voxel step of the largest (z = 0): one storey at its height, with every voxel.
  World w(60, 20, 45);
  w.slab(0).hard(0, 0, 1, 20, 20, 2).hard(50, 0, 1, 60, 20, 3);
  const NavigableSpaceResult r = navigate(w);
  const std::vector<StoreyArea> s = r.storeys();
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].floorZ, 0.05, 1e-9);
  EXPECT_EQ(s[0].voxels, r.floorVoxels);
  // The same levels for an actor whose step is below a voxel: three storeys.
  const NavigableSpaceResult flat = navigate(w, [](NavigableSpace& n) {
    Actor a = Actor::pedestrian();
    a.maxStep = 0.02;
    n.setActor(a);
    n.keepAllAbove(0.0);  // the levels are three components for this actor
  });
  EXPECT_EQ(flat.storeys().size(), 3u);
}

// ---------------------------------------------------------------------------------------------
// Which components are kept.

TEST(NavigableSpace, KeepContainingKeepsTheSeedsComponent) {
  const World w = twoStoreys(false);
  const Eigen::Vector3d onUpper = w.model->geometry().center({90, 15, 42});  // in the upper storey's layer
  const NavigableSpaceResult r = navigate(w, [&](NavigableSpace& n) { n.keepContaining(onUpper); });
  EXPECT_EQ(r.floorVoxels, kUpper);
  EXPECT_TRUE(r.isFloor(90, 15, 40));
  EXPECT_FALSE(r.isFloor(5, 15, 0));
  EXPECT_FALSE(r.components[0].kept);
  EXPECT_TRUE(r.components[1].kept);
  // A seed 0.3 m above the layer's top (z = 46), within the 0.5 m tolerance.
  const Eigen::Vector3d above = w.model->geometry().center({90, 15, 52});
  EXPECT_EQ(navigate(w, [&](NavigableSpace& n) { n.keepContaining(above); }).floorVoxels, kUpper);
}

TEST(NavigableSpace, SeedFarFromAnyFloorThrowsInvalidArgument) {
  // A floor and, on half of it, a solid block 3 m high; the seed is inside the block, 1.0 m
  // (horizontally) from the floor's layer and 1.5 m below the layer on the block's top.
  World w(60, 30, 80);
  w.slab(0).hard(30, 0, 1, 60, 30, 60);
  const Eigen::Vector3d inWall = w.model->geometry().center({45, 15, 30});
  NavigableSpace nav;
  nav.setInputGrid(w.model);
  nav.keepContaining(inWall);
  NavigableSpaceResult r;
  try {
    nav.compute(r);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("NavigableSpace"), std::string::npos) << msg;
    EXPECT_NE(msg.find("seed"), std::string::npos) << msg;
  }
  // The same world with the seed on the floor works.
  nav.keepContaining(w.model->geometry().center({10, 15, 2}));
  EXPECT_NO_THROW(nav.compute(r));
  EXPECT_TRUE(r.isFloor(10, 15, 0));
}

TEST(NavigableSpace, KeepAllAboveKeepsExactlyTheComponentsOfAtLeastThatArea) {
  // Three slabs at z = 5, 2 voxels apart: 10x10 (0.25 m^2), 20x10 (0.5 m^2), 40x10 (1.0 m^2).
  World w(80, 10, 50);
  w.hard(0, 0, 5, 10, 10, 6).hard(12, 0, 5, 32, 10, 6).hard(34, 0, 5, 74, 10, 6);
  auto keptAbove = [&](double area) {
    return navigate(w, [&](NavigableSpace& n) { n.keepAllAbove(area); });
  };
  const NavigableSpaceResult all = keptAbove(0.0);
  ASSERT_EQ(all.components.size(), 3u);
  EXPECT_EQ(all.floorVoxels, 700u);
  // "At least": a threshold equal to the middle slab's area, computed as the area is (voxels * s^2), keeps it.
  const NavigableSpaceResult half = keptAbove(200.0 * (kVoxel * kVoxel));
  EXPECT_EQ(half.floorVoxels, 600u);
  EXPECT_TRUE(half.isFloor(20, 5, 5));
  EXPECT_TRUE(half.isFloor(50, 5, 5));
  EXPECT_FALSE(half.isFloor(5, 5, 5));
  EXPECT_EQ(keptAbove(0.51).floorVoxels, 400u);
  const NavigableSpaceResult none = keptAbove(1.01);
  EXPECT_EQ(none.floorVoxels, 0u);
  EXPECT_TRUE(none.space.empty());
  EXPECT_EQ(none.labels().count(label(NavLabel::RejectedFloor)), 700u);
}

// ---------------------------------------------------------------------------------------------
// Carved models and the grid's boundary.

TEST(NavigableSpace, CarvedModelUnknownVoxelAMetreAboveRemovesTheFloorUnderIt) {
  // Carved: outside the grid is unknown, so floor voxels within 4 voxels of the grid's sides are
  // not candidates: (40 - 8)^2 = 1024 remain; one unknown voxel 1.0 m above (20, 20) removes 69.
  World w(40, 40, 45, ClassScheme::Carved);
  w.slab(0);
  EXPECT_EQ(candidatesOf(w).size(), 1024u);
  w.box(20, 20, 20, 21, 21, 21, kUnknown);
  const auto c = candidatesOf(w);
  EXPECT_EQ(c.size(), 1024u - 69u);
  EXPECT_FALSE(isCandidate(c, 20, 20, 0));
  EXPECT_FALSE(isCandidate(c, 24, 22, 0));
  EXPECT_TRUE(isCandidate(c, 24, 23, 0));
  const NavigableSpaceResult r = navigate(w);
  EXPECT_EQ(r.floorVoxels, 955u);
  EXPECT_FALSE(r.isFloor(20, 20, 0));
  EXPECT_TRUE(r.isFloor(4, 4, 0));
  EXPECT_FALSE(r.isFloor(3, 20, 0));
}

TEST(NavigableSpace, CarvedModelOnlyHardVoxelsAreFloors) {
  // Part of the ground is unknown instead of hard: it blocks, but nobody stands on it.
  World w(40, 40, 45, ClassScheme::Carved);
  w.slab(0).box(10, 10, 0, 20, 20, 1, kUnknown);
  const auto c = candidatesOf(w);
  EXPECT_EQ(c.size(), 1024u - 100u);  // the unknown patch is at dz = 0 of its neighbours: not in any kernel
  EXPECT_FALSE(isCandidate(c, 15, 15, 0));
  EXPECT_TRUE(isCandidate(c, 9, 15, 0));
  // AirLayer mode: the same, and transparent voxels are never floors.
  const auto a = candidatesOf(w, Mode::AirLayer);
  EXPECT_EQ(a.size(), 1600u - 100u);
}

TEST(NavigableSpace, CarvedModelNeedsTheWholeKernelInsideTheGrid) {
  // The cylinder's top is 36 voxels above the floor: with 37 slices the floor at z = 0 fits, with 36 not.
  World fits(20, 20, 37, ClassScheme::Carved);
  fits.slab(0);
  EXPECT_EQ(candidatesOf(fits).size(), 12u * 12u);
  World clipped(20, 20, 36, ClassScheme::Carved);
  clipped.slab(0);
  EXPECT_TRUE(candidatesOf(clipped).empty());
}

TEST(NavigableSpace, ModelFloorAtTheGridTopIsACandidateWithoutALayerAndNotNavigable) {
  // Observed behaviour: in a Model, outside the grid is air, so a hard voxel in the top slice
  // passes the kernel test and is a floor candidate (counted in `candidates`); but its layer would
  // lie entirely outside the grid, so it has no layer run, joins no component, is not navigable,
  // and labels() leaves it None (not RejectedFloor: it was under no component at all).
  World top(20, 20, 30);
  top.slab(29);
  EXPECT_EQ(candidatesOf(top).size(), 400u);
  const NavigableSpaceResult r = navigate(top);
  EXPECT_EQ(r.candidates, 400u);
  EXPECT_TRUE(r.components.empty());
  EXPECT_EQ(r.floorVoxels, 0u);
  EXPECT_EQ(r.layerVoxels, 0u);
  EXPECT_EQ(r.labels().count(label(NavLabel::None)), 20u * 20u * 30u);
  // One slice lower, the floor has a layer of a single voxel inside the grid and is navigable.
  World below(20, 20, 30);
  below.slab(28);
  const NavigableSpaceResult b = navigate(below);
  EXPECT_EQ(b.floorVoxels, 400u);
  EXPECT_EQ(b.layerVoxels, 400u);
}

// ---------------------------------------------------------------------------------------------
// Results: labels, counts, areas; AirLayer mode; misuse.

TEST(NavigableSpace, OpenFloorHasALayerOfSixVoxelsOnEveryFloorVoxel) {
  World w(40, 40, 45);
  w.slab(0);
  const NavigableSpaceResult r = navigate(w);
  EXPECT_EQ(r.candidates, 1600u);
  EXPECT_EQ(r.floorVoxels, 1600u);
  EXPECT_EQ(r.layerVoxels, 1600u * 6u);
  EXPECT_NEAR(r.floorArea(), 4.0, 1e-9);  // 2 m x 2 m
  ASSERT_EQ(r.components.size(), 1u);
  EXPECT_EQ(r.components[0].floorVoxels, 1600u);
  EXPECT_EQ(r.components[0].layerVoxels, 9600u);
  EXPECT_EQ(r.components[0].someFloorVoxel, Eigen::Vector3i(0, 0, 0));
  EXPECT_EQ(r.space.voxelCount(), 1600u * 7u);
  EXPECT_EQ(r.floor().size(), 1600u);
  const DenseGrid<std::uint8_t> labels = r.labels();
  EXPECT_EQ(labels.geometry(), w.model->geometry());
  EXPECT_EQ(labels.count(label(NavLabel::Floor)), 1600u);
  EXPECT_EQ(labels.count(label(NavLabel::Layer)), 9600u);
  EXPECT_EQ(labels.count(label(NavLabel::None)), 1600u * (45u - 7u));
  EXPECT_EQ(labels.at(20, 20, 0), label(NavLabel::Floor));
  for (int z = 1; z <= 6; ++z) EXPECT_EQ(labels.at(20, 20, z), label(NavLabel::Layer)) << z;
  EXPECT_EQ(labels.at(20, 20, 7), label(NavLabel::None));
  const std::vector<StoreyArea> s = r.storeys();
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].floorZ, 0.05, 1e-9);
  EXPECT_NEAR(s[0].area, 4.0, 1e-9);
}

TEST(NavigableSpace, AirLayerModeIgnoresHeadroomAndStopsTheLayerAtTheCeiling) {
  // A ceiling 3 voxels above the floor: no floor for the actor, but the office variant takes every
  // hard voxel with air above it, with a layer up to the ceiling (2 voxels of air here).
  World w(20, 20, 30);
  w.slab(0).hard(0, 0, 3, 20, 20, 30);
  EXPECT_EQ(navigate(w).floorVoxels, 0u);
  const NavigableSpaceResult r = navigate(w, [](NavigableSpace& n) { n.setMode(Mode::AirLayer); });
  EXPECT_EQ(r.floorVoxels, 400u);
  EXPECT_EQ(r.layerVoxels, 800u);
}

TEST(NavigableSpace, MisuseThrowsNamingTheClass) {
  NavigableSpace nav;
  NavigableSpaceResult r;
  try {
    nav.compute(r);
    FAIL() << "expected std::logic_error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("NavigableSpace"), std::string::npos) << e.what();
  }
  World w(10, 10, 10);
  w.slab(0);
  nav.setInputGrid(w.model);
  nav.setActor({0.0, 0.2, 0.25, 0.3, "flat"});
  EXPECT_THROW(nav.compute(r), std::invalid_argument);
  nav.setActor(Actor::pedestrian());
  nav.keepAllAbove(-1.0);
  EXPECT_THROW(nav.compute(r), std::invalid_argument);
  nav.keepContaining({0.1, 0.1, 0.1}, -1.0);
  EXPECT_THROW(nav.compute(r), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The chamfer reference (reference.h) itself, on hand-computed distances, so that it can be
// trusted when the distance transform is tested against it.

TEST(ReferenceChamfer345, FaceEdgeAndCornerStepsCostThreeFourAndFive) {
  DenseGrid<std::uint8_t> source(GridGeometry({3, 3, 3}, {0, 0, 0}, kVoxel), 1);
  const DenseGrid<int> d = reference::referenceChamfer345(source, {{0, 0, 0}});
  EXPECT_EQ(d.at(0, 0, 0), 0);
  EXPECT_EQ(d.at(2, 0, 0), 6);
  EXPECT_EQ(d.at(1, 1, 0), 4);
  EXPECT_EQ(d.at(1, 1, 1), 5);
  EXPECT_EQ(d.at(2, 1, 0), 7);
  EXPECT_EQ(d.at(2, 2, 2), 10);
  EXPECT_EQ(d.at(0, 2, 1), 7);
}

TEST(ReferenceChamfer345, ObstaclesForceADetourAndEnclosedVoxelsStayUnreached) {
  // 5 x 5 x 1: a wall x = 2, y = 0..3; destination (0,0); (4,0) is reached around the wall's end:
  // (0,0) -> (1,3): 4 + 3 + 3; -> (2,4): 4; -> (4,0): 4 + 4 + 3 + 3; total 28.
  DenseGrid<std::uint8_t> source(GridGeometry({5, 5, 1}, {0, 0, 0}, kVoxel), 1);
  for (int y = 0; y < 4; ++y) source.at(2, y, 0) = 0;
  DenseGrid<int> d = reference::referenceChamfer345(source, {{0, 0, 0}});
  EXPECT_EQ(d.at(4, 0, 0), 28);
  EXPECT_EQ(d.at(2, 4, 0), 14);
  EXPECT_EQ(d.at(2, 0, 0), reference::kChamferInf);  // obstacle
  // Close the gap: the right half is unreachable.
  source.at(2, 4, 0) = 0;
  d = reference::referenceChamfer345(source, {{0, 0, 0}});
  EXPECT_EQ(d.at(4, 0, 0), reference::kChamferInf);
  EXPECT_EQ(d.at(1, 4, 0), 4 + 3 + 3 + 3);
}

TEST(NavigableSpace, BadParameterNamesClassAndParameter) {
  World w(10, 10, 10);
  w.slab(0);
  auto message = [&](NavigableSpace& nav) {
    NavigableSpaceResult r;
    try {
      nav.compute(r);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  NavigableSpace nav;
  nav.setInputGrid(*w.model);  // borrowed
  nav.keepAllAbove(-1.0);
  EXPECT_EQ(message(nav), "NavigableSpace: parameter 'minArea' must be >= 0 m^2, got -1");
  nav.keepContaining({0.1, 0.1, 0.1}, -0.5);
  EXPECT_EQ(message(nav), "NavigableSpace: parameter 'seedTolerance' must be >= 0 m, got -0.5");
  nav.keepLargest();
  nav.setActor({0.0, 0.2, 0.25, 0.3, "flat"});
  const std::string actor = message(nav);
  EXPECT_EQ(actor.rfind("NavigableSpace: parameter 'actor' 'flat' is not usable at 0.05 m voxels: ", 0), 0u) << actor;
  nav.setActor(Actor::pedestrian());
  const PointSet points{Eigen::Vector3f(0.1f, 0.1f, 0.1f)};
  nav.setInputCloud(points, -0.05);
  EXPECT_EQ(message(nav), "NavigableSpace: parameter 'voxelSize' (of setInputCloud) must be > 0 m, got -0.05");
}

TEST(NavigableSpace, ComputeOverwritesItsOutputAndTakesACloud) {
  World w(20, 20, 30);
  w.slab(0);
  NavigableSpace nav;
  nav.setInputGrid(w.model);
  NavigableSpaceResult once, twice;
  nav.compute(once);
  nav.compute(twice);
  nav.compute(twice);
  EXPECT_EQ(twice.floorVoxels, once.floorVoxels);
  EXPECT_EQ(twice.layerVoxels, once.layerVoxels);
  EXPECT_EQ(twice.components.size(), once.components.size());
  EXPECT_EQ(twice.floor(), once.floor());
  // The same slab as points (voxel centres), voxelized at compute() time.
  PointSet points;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) points.push_back(w.model->geometry().center({x, y, 0}).cast<float>());
  nav.setInputCloud(points, kVoxel);
  NavigableSpaceResult fromCloud;
  nav.compute(fromCloud);
  EXPECT_GT(fromCloud.floorVoxels, 0u);
  EXPECT_LE(fromCloud.floorVoxels, 400u);
}
