// Station selection (station_planner.h): the L-shaped room, greedy against the brute-force optimum,
// the registration overlap.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "planning_worlds.h"

namespace voxnav {
namespace {

using test::PlanWorld;

/// The fraction of candidate c's surface targets that the stations before it in `order` see.
double overlapOf(const PlanTargets& t, const Visibility& v, const std::vector<std::size_t>& order, std::size_t k) {
  std::vector<std::uint8_t> mark(t.size(), 0);
  for (std::size_t j = 0; j < k; ++j) {
    for (std::uint32_t x : v.seen[order[j]]) mark[x] = 1;
  }
  std::size_t surf = 0, shared = 0;
  for (std::uint32_t x : v.seen[order[k]]) {
    if (t.isFloor(x)) continue;
    ++surf;
    shared += mark[x];
  }
  return surf == 0 ? 0.0 : static_cast<double>(shared) / static_cast<double>(surf);
}

/// The requirements of station_planner.h checked for a set of candidates, from the definition.
bool meetsRequirements(const PlanTargets& t, const Visibility& v, const std::vector<std::size_t>& set, const PlanOptions& o) {
  std::vector<std::uint8_t> any(t.size(), 0), got(t.size(), 0);
  for (const auto& s : v.seen) {
    for (std::uint32_t x : s) any[x] = 1;
  }
  for (std::size_t c : set) {
    for (std::uint32_t x : v.seen[c]) got[x] = 1;
  }
  std::vector<double> coverable(t.zones.size(), 0), covered(t.zones.size(), 0);
  for (std::size_t c = 0; c < t.floorCells; ++c) {
    for (int z : {t.cellZone[c], t.cellRoom[c]}) {
      if (z < 0) continue;
      coverable[static_cast<std::size_t>(z)] += any[c];
      covered[static_cast<std::size_t>(z)] += got[c];
    }
  }
  for (std::size_t z = 0; z < t.zones.size(); ++z) {
    if (covered[z] < std::ceil(o.floorTarget * coverable[z] - 1e-9)) return false;
  }
  double sAny = 0, sGot = 0;
  for (std::size_t x = t.floorCells; x < t.size(); ++x) {
    sAny += any[x];
    sGot += got[x];
  }
  return sGot >= std::ceil(o.surfaceTarget * sAny - 1e-9);
}

TEST(StationPlanner, LShapedRoomNeedsTwoStationsAndTwoSuffice) {
  // Arms of 8 x 2 m, a scanner reaching 5 m: no point lies within 5 m of both arms' far ends
  // (which are 8.4 m apart, and a scanner 1.5 m up reaches 4.77 m across the floor), and from the
  // part of one arm that reaches its far end the walls hide the other arm's end. Two stations, one
  // about 4 m along each arm, see both arms and the corner.
  PlanWorld w(test::kLRoom);
  const CandidateSet cand = w.candidates(0.5);
  ASSERT_GT(cand.stations.size(), 30u);
  const Visibility v = w.visibility(cand.stations, test::coarseScanner(5.0));
  std::vector<std::uint8_t> any(w.targets.size(), 0);
  for (const auto& s : v.seen) {
    for (std::uint32_t x : s) any[x] = 1;
  }
  std::size_t coverableFloor = 0;
  for (std::size_t c = 0; c < w.targets.floorCells; ++c) coverableFloor += any[c];
  for (std::size_t c = 0; c < v.seen.size(); ++c) {
    const std::size_t floorSeen = static_cast<std::size_t>(
        std::count_if(v.seen[c].begin(), v.seen[c].end(), [&](std::uint32_t x) { return w.targets.isFloor(x); }));
    EXPECT_LT(static_cast<double>(floorSeen), 0.98 * static_cast<double>(coverableFloor)) << "candidate " << c;
  }
  PlanOptions o;
  StationPlan plan;
  planStations(w.targets, v, o, plan);
  EXPECT_TRUE(plan.met) << (plan.unmet.empty() ? "" : plan.unmet.front());
  ASSERT_EQ(plan.stations.size(), 2u) << "greedy chose " << plan.greedyStations;
  EXPECT_GE(plan.greedyStations, plan.stations.size());
  RecordProperty("candidates", static_cast<int>(cand.stations.size()));
  RecordProperty("greedy", static_cast<int>(plan.greedyStations));
  RecordProperty("after_reverse_delete", static_cast<int>(plan.afterReverseDelete));
  const std::vector<std::size_t> chosen{plan.stations[0].candidate, plan.stations[1].candidate};
  EXPECT_TRUE(meetsRequirements(w.targets, v, chosen, o));
  // One in each arm.
  const Eigen::Vector3d a = cand.stations[chosen[0]].pose.position, b = cand.stations[chosen[1]].pose.position;
  EXPECT_TRUE((a.x() > 2.5 && b.y() > 2.5) || (a.y() > 2.5 && b.x() > 2.5)) << a.transpose() << " / " << b.transpose();
}

// Two rooms of 3 x 3 m joined by a 0.9 m door, and a corridor 1.6 m wide along them; walls 0.2 m.
const char* kTwoRooms =
    "grid(size = (7.4, 5.6, 3), voxel = 10cm)\n"
    "add box((0, 0, 0), (6.6, 3.4, 2.8))\n"
    "add box((0, 3.2, 0), (7.4, 5.2, 2.8))\n"
    "sub box((0.2, 0.2, 0.1), (3.2, 3.2, 2.8))\n"
    "sub box((3.4, 0.2, 0.1), (6.4, 3.2, 2.8))\n"
    "sub box((3.2, 1.2, 0.1), (3.4, 2.1, 2.2))\n"
    "sub box((0.2, 3.4, 0.1), (7.2, 5.0, 2.8))\n"
    "sub box((1.2, 3.2, 0.1), (2.1, 3.4, 2.2))\n";

TEST(StationPlanner, GreedyEqualsTheBruteForceOptimumInASmallWorld) {
  PlanWorld w(kTwoRooms);
  const CandidateSet cand = w.candidates(1.2);
  ASSERT_GE(cand.stations.size(), 6u);
  ASSERT_LE(cand.stations.size(), 16u);
  const Visibility v = w.visibility(cand.stations, test::coarseScanner(4.0, -60.0));
  PlanOptions o;
  o.overlap = 0.0;
  o.improve = false;
  StationPlan greedy;
  planStations(w.targets, v, o, greedy);
  ASSERT_TRUE(greedy.met);
  const std::size_t n = cand.stations.size();
  std::size_t best = n + 1;
  for (std::uint32_t mask = 1; mask < (1u << n); ++mask) {
    const std::size_t k = static_cast<std::size_t>(__builtin_popcount(mask));
    if (k >= best) continue;
    std::vector<std::size_t> set;
    for (std::size_t c = 0; c < n; ++c) {
      if (mask & (1u << c)) set.push_back(c);
    }
    if (meetsRequirements(w.targets, v, set, o)) best = k;
  }
  EXPECT_EQ(greedy.stations.size(), best);
  RecordProperty("candidates", static_cast<int>(n));
  RecordProperty("optimum", static_cast<int>(best));
  o.improve = true;
  StationPlan improved;
  planStations(w.targets, v, o, improved);
  EXPECT_EQ(improved.stations.size(), best);
  EXPECT_EQ(w.targets.zones.size(), 4u);  // the storey and its three rooms (the corridor is one)
}

TEST(StationPlanner, OverlapConstraintHoldsForEveryChosenStation) {
  PlanWorld w(kTwoRooms);
  const CandidateSet cand = w.candidates(0.6);
  const Visibility v = w.visibility(cand.stations, test::coarseScanner(4.0, -60.0));
  for (double overlap : {0.3, 0.5}) {
    PlanOptions o;
    o.overlap = overlap;
    StationPlan plan;
    planStations(w.targets, v, o, plan);
    ASSERT_GE(plan.stations.size(), 2u);
    std::vector<std::size_t> order;
    for (const PlannedStation& s : plan.stations) order.push_back(s.candidate);
    EXPECT_TRUE(overlapHolds(w.targets, v, order, overlap));
    for (std::size_t k = 1; k < order.size(); ++k) {
      const double f = overlapOf(w.targets, v, order, k);
      EXPECT_GE(f, overlap - 1e-9) << "station " << k;
      EXPECT_NEAR(plan.stations[k].overlap, f, 1e-12);
    }
  }
}

/// With every target required, greedy order means: from station `from` on, no later station of
/// the plan adds more weight than an earlier one, given the stations before it.
void expectGreedyOrder(const PlanTargets& t, const Visibility& v, const StationPlan& plan, const PlanOptions& o, std::size_t from) {
  std::vector<std::uint8_t> covered(t.size(), 0);
  auto gain = [&](std::size_t c) {
    double g = 0.0;
    for (std::uint32_t x : v.seen[c]) g += covered[x] ? 0.0 : (t.isFloor(x) ? o.floorWeight : o.surfaceWeight);
    return g;
  };
  for (std::size_t k = 0; k < plan.stations.size(); ++k) {
    for (std::size_t j = k + 1; j < plan.stations.size() && k >= from; ++j) {
      EXPECT_GE(gain(plan.stations[k].candidate), gain(plan.stations[j].candidate)) << "station " << k << " before " << j;
    }
    for (std::uint32_t x : v.seen[plan.stations[k].candidate]) covered[x] = 1;
  }
}

/// The two rooms at 0.6 m spacing, a 3 m scanner, every target required and no overlap: the local
/// search takes greedy's 9 stations to 7.
struct OrderWorld {
  PlanWorld w{kTwoRooms};
  CandidateSet cand = w.candidates(0.6);
  Visibility v = w.visibility(cand.stations, test::coarseScanner(3.0, -60.0));
  PlanOptions o = [] {
    PlanOptions p;
    p.floorTarget = 1.0;
    p.surfaceTarget = 1.0;
    p.overlap = 0.0;
    return p;
  }();
};

TEST(StationPlanner, FinalStationsComeInGreedyOrder) {
  // With every target required (targets 1) every uncovered target counts, so greedy order means:
  // at each position no later station of the plan would add more weight. Overlap 0 makes every
  // order admissible. The local search (reverse-delete, swaps) changes the set; the order must
  // still be greedy's over the final set, so that the first k stations scanned cover the most.
  const OrderWorld ow;
  StationPlan plan;
  planStations(ow.w.targets, ow.v, ow.o, plan);
  ASSERT_GE(plan.stations.size(), 3u);
  RecordProperty("greedy", static_cast<int>(plan.greedyStations));
  RecordProperty("final", static_cast<int>(plan.stations.size()));
  RecordProperty("swaps", static_cast<int>(plan.swaps));
  EXPECT_TRUE(plan.greedyStations > plan.stations.size() || plan.swaps > 0) << "the local search changed nothing";
  expectGreedyOrder(ow.w.targets, ow.v, plan, ow.o, 0);
}

TEST(StationPlanner, TheOrderStartsAtAStationThatSeesTheFloorNearestTheStart) {
  // The same set, ordered from the start point: in each room's far corner in turn, the first
  // station sees the floor cell nearest it, the set is the one planned without a start, and after
  // the first the order is greedy's (as in FinalStationsComeInGreedyOrder).
  OrderWorld ow;
  const PlanTargets& t = ow.w.targets;
  StationPlan free;
  planStations(t, ow.v, ow.o, free);
  std::vector<std::size_t> freeSet;
  for (const PlannedStation& st : free.stations) freeSet.push_back(st.candidate);
  std::sort(freeSet.begin(), freeSet.end());
  std::size_t firstsDiffer = 0;
  for (const Eigen::Vector3d start : {Eigen::Vector3d(0.4, 0.4, 0.1), Eigen::Vector3d(6.2, 0.4, 0.1), Eigen::Vector3d(7.0, 4.8, 0.1)}) {
    ow.o.startNear = start;
    StationPlan plan;
    planStations(t, ow.v, ow.o, plan);
    std::vector<std::size_t> set;
    for (const PlannedStation& st : plan.stations) set.push_back(st.candidate);
    std::sort(set.begin(), set.end());
    EXPECT_EQ(set, freeSet);
    std::size_t nearest = 0;
    for (std::size_t x = 1; x < t.floorCells; ++x) {
      if ((t.point[x].cast<double>() - start).norm() < (t.point[nearest].cast<double>() - start).norm()) nearest = x;
    }
    const auto& first = ow.v.seen[plan.stations[0].candidate];
    EXPECT_TRUE(std::binary_search(first.begin(), first.end(), static_cast<std::uint32_t>(nearest))) << start.transpose();
    firstsDiffer += plan.stations[0].candidate != free.stations[0].candidate ? 1 : 0;
    expectGreedyOrder(t, ow.v, plan, ow.o, 1);
  }
  EXPECT_GE(firstsDiffer, 1u) << "the start never changed the first station";
  StationPlanner p;
  p.setInputTargets(t);
  p.setInputVisibility(ow.v);
  p.setStartNear(Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0.0, 0.0));
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

TEST(StationPlanner, BadParameterNamesClassAndParameter) {
  PlanWorld w(kTwoRooms);
  const Visibility v;
  StationPlanner p;
  EXPECT_THROW(p.validate(), std::logic_error);
  p.setInputTargets(w.targets);
  p.setInputVisibility(v);
  p.setOverlap(1.5);
  try {
    p.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("StationPlanner: parameter 'overlap'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace voxnav

namespace voxnav {
namespace {

/// The plain reference of overlapOrder: each first station tried, then after every addition every
/// member scanned from the start for the first admissible one.
std::vector<std::size_t> overlapOrderReference(const PlanTargets& t, const Visibility& v, const std::vector<std::size_t>& set,
                                               double overlap) {
  if (overlapHolds(t, v, set, overlap)) return set;
  for (std::size_t first = 0; first < set.size(); ++first) {
    std::vector<std::uint8_t> mark(t.size(), 0), used(set.size(), 0);
    std::vector<std::size_t> result{set[first]};
    used[first] = 1;
    for (std::uint32_t x : v.seen[set[first]]) mark[x] = 1;
    for (bool progress = true; progress && result.size() < set.size();) {
      progress = false;
      for (std::size_t k = 0; k < set.size() && !progress; ++k) {
        if (used[k]) continue;
        std::size_t surf = 0, shared = 0;
        for (std::uint32_t x : v.seen[set[k]]) {
          if (t.isFloor(x)) continue;
          ++surf;
          shared += mark[x];
        }
        if (surf == 0 ? overlap > 0.0 : static_cast<double>(shared) < overlap * static_cast<double>(surf) - 1e-9) continue;
        used[k] = 1;
        result.push_back(set[k]);
        for (std::uint32_t x : v.seen[set[k]]) mark[x] = 1;
        progress = true;
      }
    }
    if (result.size() == set.size()) return result;
  }
  return {};
}

}  // namespace

TEST(StationPlanner, OverlapOrderEqualsThePlainReferenceOnRandomWorlds) {
  // Random worlds: 300 targets (the first 60 floor cells), 40 candidates each seeing a window of
  // surface targets around its own place on a line (neighbours share more), some floor cells, and
  // now and then no surface at all. Random sets of 2-12 candidates in random order; overlaps from
  // 0 to 0.6, so that some orders hold, some need reordering and some cannot be ordered at all.
  std::mt19937 rng(7);
  std::size_t reordered = 0, impossible = 0, held = 0;
  for (int world = 0; world < 30; ++world) {
    PlanTargets t;
    t.point.assign(300, Eigen::Vector3f::Zero());
    t.floorCells = 60;
    Visibility v;
    std::vector<std::pair<int, std::size_t>> centres;
    for (int c = 0; c < 40; ++c) {
      std::vector<std::uint32_t> s;
      const int centre = 60 + static_cast<int>(rng() % 240), half = 5 + static_cast<int>(rng() % 30);
      centres.emplace_back(centre, static_cast<std::size_t>(c));
      const bool blind = rng() % 10 == 0;
      for (int x = 0; x < 300; ++x) {
        const bool floor = x < 60 && rng() % 4 == 0;
        const bool surface = !blind && x >= 60 && std::abs(x - centre) <= half && rng() % 3 != 0;
        if (floor || surface) s.push_back(static_cast<std::uint32_t>(x));
      }
      v.seen.push_back(std::move(s));
    }
    std::sort(centres.begin(), centres.end());
    std::vector<std::size_t> byCentre;
    for (const auto& [centre, c] : centres) byCentre.push_back(c);
    for (int trial = 0; trial < 40; ++trial) {
      // A run of candidates neighbouring on the line (or any, every fourth trial), shuffled.
      std::vector<std::size_t> set;
      const std::size_t n = 2 + rng() % 11, from = rng() % (40 - n);
      for (std::size_t k = 0; k < n; ++k) set.push_back(trial % 4 == 0 ? rng() % 40 : byCentre[from + k]);
      std::sort(set.begin(), set.end());
      set.erase(std::unique(set.begin(), set.end()), set.end());
      std::shuffle(set.begin(), set.end(), rng);
      const double overlap = 0.1 * static_cast<double>(rng() % 7);
      const std::vector<std::size_t> got = overlapOrder(t, v, set, overlap);
      ASSERT_EQ(got, overlapOrderReference(t, v, set, overlap)) << "world " << world << ", trial " << trial;
      if (got.empty()) {
        ++impossible;
      } else {
        ++(got == set ? held : reordered);
        EXPECT_TRUE(overlapHolds(t, v, got, overlap));
      }
    }
  }
  // Measured: 366 held, 162 reordered, 672 impossible.
  EXPECT_GT(reordered, 50u);
  EXPECT_GT(impossible, 50u);
  EXPECT_GT(held, 50u);
}

}  // namespace voxnav
