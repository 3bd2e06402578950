// What a candidate sees (visibility.h): the scanner model's limits, the incidence limit, and the
// optimised computation against a small, obviously correct reference on random worlds.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "planning_worlds.h"

namespace voxnav {
namespace {

using test::PlanWorld;

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// An empty room 8 x 3 m inside (x 0.5 .. 8.5, y 0.5 .. 3.5), slab top at 0.1 m, open at the top.
const char* kHall =
    "grid(size = (9, 4, 3), voxel = 10cm)\n"
    "add box((0.3, 0.3, 0), (8.7, 3.7, 2.8))\n"
    "sub box((0.5, 0.5, 0.1), (8.5, 3.5, 2.8))\n";

Station stationAt(double x, double y, double z) {
  Station s;
  s.name = "s";
  s.pose.position = {x, y, z};
  return s;
}

bool contains(const std::vector<std::uint32_t>& v, std::uint32_t x) { return std::binary_search(v.begin(), v.end(), x); }

TEST(VisibilityAnalysis, IncidenceLimitRemovesGrazingHits) {
  // A scanner 0.3 m above the floor in an empty room: a floor cell at horizontal distance d is seen
  // at incidence atan(d / 0.3), so with an 80 degree limit only cells nearer than
  // 0.3 * tan(80) = 1.70 m are seen; with 89.9 degrees the whole floor is.
  PlanWorld w(kHall);
  const std::vector<Station> st{stationAt(1.55, 2.05, 0.4)};
  const ScannerModel scanner = test::coarseScanner();
  const Visibility strict = w.visibility(st, scanner, 80.0);
  const Visibility loose = w.visibility(st, scanner, 89.9);
  std::size_t grazing = 0;
  for (std::uint32_t t = 0; t < w.targets.floorCells; ++t) {
    const Eigen::Vector3d p = w.targets.point[t].cast<double>();
    const double d = std::hypot(p.x() - 1.55, p.y() - 2.05);
    const double incidence = std::atan2(d, 0.3) * 180.0 / kPi;
    if (std::abs(incidence - 80.0) < 0.05) continue;
    EXPECT_EQ(contains(strict.seen[0], t), incidence < 80.0) << "cell at " << d << " m";
    EXPECT_TRUE(contains(loose.seen[0], t)) << "cell at " << d << " m";
    grazing += incidence >= 80.0;
  }
  EXPECT_GT(grazing, w.targets.floorCells / 2);  // most of the 8 m hall lies beyond 1.70 m

  // A target seen only at grazing incidence is not covered by a plan.
  StationPlan plan;
  PlanOptions o;
  o.surfaceTarget = 0.0;
  planStations(w.targets, strict, o, plan);
  ASSERT_EQ(plan.stations.size(), 1u);
  for (std::uint32_t t = 0; t < w.targets.floorCells; ++t) {
    if (!contains(strict.seen[0], t)) {
      EXPECT_EQ(plan.firstCover[t], -1);
    }
  }
}

TEST(VisibilityAnalysis, BlindConeRangeAndFloorSamplingFollowTheScanner) {
  // Scanner 1.5 m above the floor, elevations 90 .. -60: the floor nearer than 1.5 * tan(30 deg) =
  // 0.866 m lies in the blind cone; range 4 m: floor beyond sqrt(16 - 2.25) = 3.71 m is out of range;
  // beams 1 degree apart space r^2 / h * (pi / 180) on the floor, so a 0.2 m spacing limit keeps
  // r <= 4.15 m (already beyond the range) and 0.1 m keeps r <= 2.93 m.
  PlanWorld w(kHall);
  const std::vector<Station> st{stationAt(4.55, 2.05, 1.6)};
  const ScannerModel scanner = test::coarseScanner(4.0, -60.0);
  const Visibility v = w.visibility(st, scanner, 89.0, 0.1);
  std::size_t seen = 0;
  for (std::uint32_t t = 0; t < w.targets.floorCells; ++t) {
    const Eigen::Vector3d p = w.targets.point[t].cast<double>();
    const double d = std::hypot(p.x() - 4.55, p.y() - 2.05);
    const double r = std::hypot(d, 1.5);
    const double elevation = -std::atan2(1.5, d) * 180.0 / kPi;
    const double spacing = r * r / 1.5 * kPi / 180.0;
    if (std::abs(elevation + 60.5) < 0.05 || std::abs(spacing - 0.1) < 1e-3) continue;
    const bool expected = elevation >= -60.5 && r <= 4.0 && spacing <= 0.1;
    EXPECT_EQ(contains(v.seen[0], t), expected) << "cell at " << d << " m";
    seen += expected;
  }
  EXPECT_GT(seen, 50u);
}

// ---- the reference ---------------------------------------------------------------------------

/// Does the segment from o to p (m) enter a hard voxel before r - tol? A plain Amanatides-Woo walk
/// in double precision, one voxel at a time.
bool referenceBlocked(const VoxelModel& m, const Eigen::Vector3d& o, const Eigen::Vector3d& p) {
  const GridGeometry& g = m.geometry();
  const double s = g.voxelSize;
  const Eigen::Vector3d d = (p - o).normalized();
  const double r = (p - o).norm(), stop = r - 0.1 * s;
  Eigen::Vector3i v = g.voxelOf(o);
  double tMax[3], tDelta[3];
  int step[3];
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) {
      step[a] = 1;
      tMax[a] = (g.origin[a] + (v[a] + 1) * s - o[a]) / d[a];
      tDelta[a] = s / d[a];
    } else if (d[a] < 0) {
      step[a] = -1;
      tMax[a] = (g.origin[a] + v[a] * s - o[a]) / d[a];
      tDelta[a] = -s / d[a];
    } else {
      step[a] = 0;
      tMax[a] = kInf;
      tDelta[a] = kInf;
    }
  }
  double t = 0.0;
  while (t < stop) {
    if (g.contains(v) && m.at(v) != kAir) return true;
    const int a = tMax[0] <= tMax[1] ? (tMax[0] <= tMax[2] ? 0 : 2) : (tMax[1] <= tMax[2] ? 1 : 2);
    t = tMax[a];
    v[a] += step[a];
    tMax[a] += tDelta[a];
  }
  return false;
}

/// The reference rule for one pair, written from the definition (visibility.h).
bool referenceSees(const VoxelModel& m, const PlanTargets& targets, std::size_t t, const Eigen::Vector3d& o,
                   const ScannerModel& sc, double incidenceLimit, double floorSpacing) {
  const double s = targets.geometry.voxelSize;
  Eigen::Vector3d p = targets.point[t].cast<double>();
  double cosInc = -1.0;
  if (targets.isFloor(t)) {
    cosInc = (o - p).normalized().z();
  } else {
    const Eigen::Vector3d centre = p;
    const Eigen::Vector3d normals[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
    for (int f = 0; f < 6; ++f) {
      if (!(targets.faces[t] & (1 << f))) continue;
      const Eigen::Vector3d c = centre + 0.5 * s * normals[f];
      const double ci = normals[f].dot((o - c).normalized());
      if (ci > cosInc) {
        cosInc = ci;
        p = c;
      }
    }
  }
  const double incidence = std::acos(std::max(-1.0, std::min(1.0, cosInc))) * 180.0 / kPi;
  if (!(incidence < incidenceLimit)) return false;
  const Eigen::Vector3d d = p - o;
  const double r = d.norm();
  if (r < sc.minRange || r > sc.maxRange) return false;
  const double elevation = std::atan2(d.z(), std::hypot(d.x(), d.y())) * 180.0 / kPi;
  const double lowest = sc.elevationMaxDeg - (sc.rows - 1) * sc.elevationStepDeg;
  if (elevation < lowest - 0.5 * sc.elevationStepDeg || elevation > sc.elevationMaxDeg + 0.5 * sc.elevationStepDeg) return false;
  if (targets.isFloor(t)) {
    const double el = sc.elevationStepDeg * kPi / 180.0, az = sc.azimuthStepDeg * kPi / 180.0;
    if (std::max(r * el / cosInc, std::hypot(d.x(), d.y()) * az) > floorSpacing) return false;
  }
  return !referenceBlocked(m, o, p);
}

TEST(VisibilityAnalysis, AgreesWithAPlainReferenceOnRandomWorlds) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t pairs = 0, seenPairs = 0, mismatches = 0;
  for (int world = 0; world < 4; ++world) {
    std::ostringstream script;
    script << "grid(size = (6, 5, 3), voxel = 10cm)\n"
           << "add box((0.1, 0.1, 0), (5.9, 4.9, 2.8))\n"
           << "sub box((0.3, 0.3, 0.1), (5.7, 4.7, 2.8))\n";
    for (int k = 0; k < 7; ++k) {
      const double x = 0.3 + 4.5 * u(rng), y = 0.3 + 3.7 * u(rng);
      const double z0 = u(rng) < 0.5 ? 0.1 : 0.4 + 1.2 * u(rng);
      script << "add box((" << x << ", " << y << ", " << z0 << "), (" << x + 0.2 + 0.8 * u(rng) << ", "
             << y + 0.2 + 0.8 * u(rng) << ", " << z0 + 0.1 + 1.0 * u(rng) << "))\n";
    }
    TargetOptions to;
    to.cellSize = 0.2;
    to.surfaceStride = 3;
    PlanWorld w(script.str(), to);
    std::vector<Station> st;
    while (st.size() < 8) {
      const Eigen::Vector3d p(0.4 + 5.2 * u(rng), 0.4 + 4.2 * u(rng), 0.3 + 2.2 * u(rng));
      const Eigen::Vector3i v = w.model->geometry().voxelOf(p);
      if (w.model->at(v) == kAir) st.push_back(stationAt(p.x(), p.y(), p.z()));
    }
    const ScannerModel sc = test::coarseScanner(5.0, -70.0);
    const double spacing = 0.15;
    const Visibility one = w.visibility(st, sc, 75.0, spacing, 1);
    const Visibility two = w.visibility(st, sc, 75.0, spacing, 2);
    EXPECT_EQ(one.seen, two.seen);  // the same for any thread count
    for (std::size_t c = 0; c < st.size(); ++c) {
      for (std::uint32_t t = 0; t < w.targets.size(); ++t) {
        const bool ref = referenceSees(*w.model, w.targets, t, st[c].pose.position, sc, 75.0, spacing);
        ++pairs;
        seenPairs += ref;
        if (ref != contains(one.seen[c], t)) ++mismatches;
      }
    }
  }
  EXPECT_GT(seenPairs, pairs / 20);
  // Float (VoxelScene) and double (the reference) disagree only on rays through a voxel edge or
  // corner to within float precision: none is expected among these random pairs.
  EXPECT_EQ(mismatches, 0u) << "of " << pairs << " pairs";
}

TEST(VisibilityAnalysis, BadParameterNamesClassAndParameter) {
  PlanWorld w(kHall);
  const std::vector<Station> st{stationAt(1.55, 2.05, 1.6)};
  VisibilityAnalysis va;
  EXPECT_THROW(va.validate(), std::logic_error);
  va.setScene(*w.scene);
  va.setInputTargets(w.targets);
  va.setInputCandidates(st);
  va.setIncidenceLimit(95.0);
  try {
    va.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("VisibilityAnalysis: parameter 'incidenceLimit'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace voxnav
