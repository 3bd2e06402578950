// EvidenceCompletion: the station prior, floor and air inference from sparse sampling, on worlds
// whose truth is known voxel by voxel (simulated scans of hand-built models).

#include <voxnav/carving/carving_evaluation.h>
#include <voxnav/carving/evidence_completion.h>
#include <voxnav/carving/three_class_carver.h>
#include <voxnav/sensor/scan_sampling.h>
#include <voxnav/simulation/scan_simulator.h>
#include <voxnav/simulation/voxel_scene.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace voxnav {
namespace {

constexpr double kS = 0.05;  // voxel size (m)

/// A room of 5 cm voxels: a floor slab (top at z = 0), walls and a ceiling 2.6 m up, `nx` x `ny`
/// voxels inside; the grid origin sits one wall voxel and one slab voxel below the inside.
std::shared_ptr<VoxelModel> room(int nx, int ny) {
  const GridGeometry g(Eigen::Vector3i(nx + 2, ny + 2, 56), Eigen::Vector3d(-kS, -kS, -2 * kS), kS);
  auto m = std::make_shared<VoxelModel>(g, kHard);
  for (int z = 2; z < 54; ++z)
    for (int y = 1; y <= ny; ++y)
      for (int x = 1; x <= nx; ++x) m->at(x, y, z) = kAir;
  return m;
}

/// The demo scanner (elevation 90 .. -60: a 30 degree blind cone) at `step` degrees (`azimuthStep`
/// when given), no minimum range.
ScannerModel scanner(double step, double lowest = -60.0, double azimuthStep = 0.0) {
  ScannerModel s = ScannerModel::demo();
  s.azimuthStepDeg = azimuthStep > 0.0 ? azimuthStep : step;
  s.elevationStepDeg = step;
  s.columns = static_cast<int>(std::lround(360.0 / s.azimuthStepDeg));
  s.rows = static_cast<int>(std::floor((90.0 - lowest) / step + 1e-9)) + 1;
  s.minRange = 0.0;
  return s;
}

std::vector<ScanCloud> scan(const std::shared_ptr<VoxelModel>& truth, const ScannerModel& sc,
                            const std::vector<Eigen::Vector3d>& positions) {
  ScanSimulator sim;
  sim.setScene(std::make_shared<VoxelScene>(truth, ClassScheme::Model));
  sim.setScanner(sc);
  std::vector<ScanCloud> out;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    Station st;
    st.name = "s" + std::to_string(i);
    st.pose.position = positions[i];
    ScanResult r;
    sim.simulate(st, r);
    out.push_back(scanCloudFrom(r));
  }
  return out;
}

CarvedModel carveAll(const GridGeometry& g, const std::vector<ScanCloud>& scans) {
  ThreeClassCarver c;
  c.setGeometry(g);
  c.setMissPolicy(MissPolicy::CarveToMaxRange);
  c.setInputScans(scans);
  CarvedModel out;
  c.compute(out);
  return out;
}

CompletedModel complete(const VoxelModel& carved, const std::vector<EvidenceStation>& stations, bool prior = true,
                        bool floor = true, bool air = true, int threads = 0) {
  EvidenceCompletion e;
  e.setInputGrid(carved, ClassScheme::Carved);
  e.setStations(stations);
  e.setStationPrior(prior);
  e.setFloorInference(floor);
  e.setAirInference(air);
  e.setThreads(threads);
  CompletedModel out;
  e.compute(out);
  return out;
}

TEST(EvidenceCompletion, TheStationPriorFillsTheBlindConeDownToTheFloor) {
  // A 4 x 4 m room, one station 1.6 m above the floor in its middle: with a 30 degree blind cone
  // the floor within 1.6 tan 30 = 0.92 m of it is unknown; the prior makes it inferred floor and
  // the cone above it inferred air, and nothing it infers contradicts the truth.
  auto truth = room(80, 80);
  const std::vector<ScanCloud> scans = scan(truth, scanner(0.5), {{2.02, 2.02, 1.6}});
  const CarvedModel carved = carveAll(truth->geometry(), scans);
  const CompletedModel done = complete(carved.model, evidenceStations(scans), true, false, false);
  ASSERT_EQ(done.stats.stations.size(), 1u);
  const StationPrior& p = done.stats.stations[0];
  ASSERT_TRUE(p.applied) << p.why;
  EXPECT_NEAR(p.floorZ, 0.0, 1e-9);
  EXPECT_NEAR(p.coneRadius, 1.6 * std::tan(30.0 * M_PI / 180.0), 0.03);
  // The disc of radius 0.92 m holds pi r^2 / s^2 = 1,064 floor voxels; those the beams missed are inferred.
  const double disc = M_PI * p.coneRadius * p.coneRadius / (kS * kS);
  EXPECT_GT(static_cast<double>(done.stats.priorFloor), 0.85 * disc);
  EXPECT_LT(static_cast<double>(done.stats.priorFloor), 1.10 * disc);
  // The cone above the disc: a third of the disc times the height, in voxels.
  const double cone = disc * (1.6 / kS) / 3.0;
  EXPECT_GT(static_cast<double>(done.stats.priorAir), 0.7 * cone);
  EXPECT_LT(static_cast<double>(done.stats.priorAir), 1.1 * cone);
  const CarvingEvaluation e = evaluateCarving(done.model, *truth);
  EXPECT_EQ(e.airInferredHard, 0u);
  EXPECT_EQ(e.hardInferredTransparent, 0u);
  EXPECT_EQ(e.hardInferredHard, done.stats.priorFloor);
  // Observed voxels are never changed.
  for (std::size_t i = 0; i < carved.model.size(); ++i) {
    if (carved.model[i] != kUnknown) {
      ASSERT_EQ(done.model[i], carved.model[i]) << "voxel " << i;
    }
  }
}

TEST(EvidenceCompletion, NeverTurnsAStairwellOrAWideGapIntoFloor) {
  // A 6 x 6 m room whose floor has a stairwell opening (1.0 x 2.0 m, starting 0.5 m from a
  // station: inside its blind cone) and a 30 cm slot across the room 2.5 m from the stations: at
  // that distance a 0.5 degree scanner 1.6 m up samples the floor every (1.6^2 + 2.5^2) / 1.6 *
  // 0.0087 = 0.077 m, so the slot is four times wider than a gap the sampling can explain. The
  // openings go down to the slab's bottom and beyond (the grid's bottom voxels are air).
  auto truth = room(120, 120);
  VoxelModel& m = *truth;
  for (int z = 0; z < 2; ++z) {
    for (int y = 1; y <= 120; ++y)
      for (int x = 1; x <= 120; ++x) {
        const double wx = (x + 0.5) * kS - kS, wy = (y + 0.5) * kS - kS;
        const bool stairwell = wx >= 2.5 && wx < 3.5 && wy >= 1.0 && wy < 3.0;
        const bool slot = wy >= 4.5 && wy < 4.8;
        if (stairwell || slot) m.at(x, y, z) = kAir;
      }
  }
  const std::vector<Eigen::Vector3d> stations = {{2.0, 2.0, 1.6}, {4.5, 1.5, 1.6}};
  const std::vector<ScanCloud> scans = scan(truth, scanner(0.5), stations);
  const CarvedModel carved = carveAll(truth->geometry(), scans);
  const CompletedModel done = complete(carved.model, evidenceStations(scans));
  EXPECT_GT(done.stats.priorFloor + done.stats.inferredFloor, 0u);
  const CarvingEvaluation e = evaluateCarving(done.model, *truth);
  EXPECT_EQ(e.airInferredHard, 0u) << "an opening was made floor";
  EXPECT_EQ(e.hardInferredTransparent, 0u) << "a solid was made air";
  // Nothing inferred inside the openings at floor height.
  std::size_t inOpenings = 0;
  for (int y = 1; y <= 120; ++y)
    for (int x = 1; x <= 120; ++x)
      if (m.at(x, y, 1) == kAir && done.model.at(x, y, 1) == kInferredHard) ++inOpenings;
  EXPECT_EQ(inOpenings, 0u);
}

TEST(EvidenceCompletion, FloorInferenceClosesTheSieveOfFarFloorAndOnlyThat) {
  // A 12 x 3 m corridor scanned at 1 degree in elevation (0.2 in azimuth, so that the air is not
  // a sieve too) from 1.0 m above its floor at one end: beyond a few metres the rows of floor
  // returns are (1 + d^2) * 0.0175 m apart, wider than a voxel, and the strict model's floor is a
  // sieve. Floor inference turns most of the unknown floor under carved air into inferred floor,
  // and none of it where the truth is air.
  auto truth = room(240, 60);
  const std::vector<ScanCloud> scans = scan(truth, scanner(1.0, -60.0, 0.2), {{0.5, 1.5, 1.0}});
  const CarvedModel carved = carveAll(truth->geometry(), scans);
  const CompletedModel floorOnly = complete(carved.model, evidenceStations(scans), false, true, false);
  std::size_t unknownStrict = 0, unknownAfter = 0;
  for (int y = 1; y <= 60; ++y)
    for (int x = 1; x <= 240; ++x) {
      const double d = (x + 0.5) * kS - kS - 0.5;
      if (d < 3.0 || d > 8.0) continue;  // the sieve band
      unknownStrict += carved.model.at(x, y, 1) == kUnknown ? 1 : 0;
      unknownAfter += floorOnly.model.at(x, y, 1) == kUnknown ? 1 : 0;
    }
  ASSERT_GT(unknownStrict, 1000u) << "the sampling should leave the far floor a sieve";
  EXPECT_LT(unknownAfter, unknownStrict / 3);
  const CarvingEvaluation e = evaluateCarving(floorOnly.model, *truth);
  EXPECT_EQ(e.airInferredHard, 0u);
  EXPECT_EQ(e.hardInferredTransparent, 0u);
  EXPECT_GT(e.hardInferredHard, 0u);
}

/// A 10 x 2 m corridor whose floor (top at z = 0) steps down by `drop` voxels 4 m along it, a
/// ceiling 2.4 m up; the grid's origin is 10 voxels below z = 0.
std::shared_ptr<VoxelModel> steppedCorridor(int drop) {
  constexpr int nx = 200, ny = 40;
  const GridGeometry g(Eigen::Vector3i(nx + 2, ny + 2, 60), Eigen::Vector3d(-kS, -kS, -10 * kS), kS);
  auto m = std::make_shared<VoxelModel>(g, kHard);
  for (int z = 0; z < 58; ++z)
    for (int y = 1; y <= ny; ++y)
      for (int x = 1; x <= nx; ++x) {
        const bool lower = g.center({x, y, z}).x() >= 4.0;
        if (z >= (lower ? 10 - drop : 10)) m->at(x, y, z) = kAir;
      }
  return m;
}

TEST(EvidenceCompletion, FloorInferenceClosesTheShadowBehindAStepDownNoHigherThanTheActorsStep) {
  // A robot's scanner 0.35 m above the floor at x = 1 m looks down a corridor whose floor steps
  // down 4 m along it. The step's edge, 3 m away, hides the lower floor behind it for
  // drop * 3 / 0.35 m: 1.29 m for a 15 cm step, 3.4 m for a 40 cm drop. Floor inference closes the
  // shadow of the step (0.15 m, lower than the pedestrian's 0.25 m: setMaxStepDown) and leaves that
  // of the drop unknown, and of a 15 cm step when the highest step is set to 10 cm.
  for (const int drop : {3, 8}) {
    SCOPED_TRACE(testing::Message() << "a drop of " << drop << " voxels");
    auto truth = steppedCorridor(drop);
    const std::vector<ScanCloud> scans = scan(truth, scanner(0.2, -60.0, 1.0), {{1.0, 1.0, 0.35}});
    const CarvedModel carved = carveAll(truth->geometry(), scans);
    const double shadow = drop * kS * 3.0 / 0.35;
    auto band = [&](const VoxelModel& m, std::uint8_t value) {  // lower floor voxels in the shadow, near y = 1 m
      std::size_t n = 0, all = 0;
      for (int y = 1; y <= 40; ++y)
        for (int x = 1; x <= 200; ++x) {
          const Eigen::Vector3d c = m.geometry().center({x, y, 9 - drop});
          if (std::abs(c.y() - 1.0) > 0.3 || c.x() < 4.05 || c.x() > 4.0 + 0.8 * shadow) continue;
          ++all;
          n += m.at(x, y, 9 - drop) == value ? 1 : 0;
        }
      return std::pair<std::size_t, std::size_t>{n, all};
    };
    const auto [unknown, all] = band(carved.model, kUnknown);
    ASSERT_GT(all, 100u);
    EXPECT_GT(unknown, all * 9 / 10) << "the edge should hide the lower floor behind it";
    for (const double maxStep : {0.25, 0.10}) {
      EvidenceCompletion e;
      e.setInputGrid(carved.model, ClassScheme::Carved);
      e.setStations(evidenceStations(scans));
      e.setMaxStepDown(maxStep);
      CompletedModel done;
      e.compute(done);
      const auto [inferred, same] = band(done.model, kInferredHard);
      if (drop * kS <= maxStep) {
        EXPECT_GT(inferred, all * 8 / 10) << "the step's shadow should be floor (highest step " << maxStep << " m)";
      } else {
        EXPECT_EQ(inferred, 0u) << "the shadow of a drop higher than " << maxStep << " m was made floor";
      }
      const CarvingEvaluation ev = evaluateCarving(done.model, *truth);
      EXPECT_EQ(ev.airInferredHard, 0u);
      EXPECT_EQ(ev.hardInferredTransparent, 0u);
    }
  }
}

/// A flight of 7 closed-riser steps up along x from x = 2 m (rise 4 voxels = 0.2 m, going 0.3 m) to
/// an upper floor 1.4 m up at x >= 4.1 m, 1.2 m wide, under a ceiling 4 m up. Floor tops: voxel
/// layer 10 at the bottom (z = 0 m), 10 + 4 (k + 1) on step k.
std::shared_ptr<VoxelModel> flightOfSteps() {
  constexpr int nx = 160, ny = 24;
  const GridGeometry g(Eigen::Vector3i(nx + 2, ny + 2, 92), Eigen::Vector3d(-kS, -kS, -10 * kS), kS);
  auto m = std::make_shared<VoxelModel>(g, kHard);
  for (int y = 1; y <= ny; ++y)
    for (int x = 1; x <= nx; ++x) {
      const double wx = g.center({x, y, 0}).x();
      const int k = wx < 2.0 ? -1 : std::min(6, static_cast<int>(std::floor((wx - 2.0) / 0.3)));
      for (int z = 10 + 4 * (k + 1); z < 90; ++z) m->at(x, y, z) = kAir;
    }
  return m;
}

TEST(EvidenceCompletion, FloorInferenceClosesTheBackOfEachTreadInTheShadowOfTheNextStepsEdge) {
  // Scanned from the upper floor, 0.5 m past the top step, with a full-dome scanner: the edge of
  // step k + 1 hides the back of tread k (0.2 m * e / h behind it: 10-18 cm). A robot's scanner at
  // the foot of the flight, 0.3 m up, sees the risers, not the treads. Floor inference makes the
  // hidden backs floor (behind the edge of a step up toward the station no higher than the actor's
  // step, with the riser seen by the other station) and puts no floor where the truth has air.
  auto truth = flightOfSteps();
  const std::vector<ScanCloud> scans =
      scan(truth, scanner(0.2, -89.0), {{4.625, 0.625, 1.4 + 1.525}, {0.825, 0.625, 0.325}});
  const CarvedModel carved = carveAll(truth->geometry(), scans);
  auto backs = [&](const VoxelModel& m, std::uint8_t value) {  // the top voxels of steps 0-5, 15 cm in front of the next riser
    std::size_t n = 0, all = 0;
    for (int k = 0; k <= 5; ++k)
      for (int y = 4; y <= 21; ++y)
        for (int x = 1; x <= 160; ++x) {
          const double wx = m.geometry().center({x, y, 0}).x(), riser = 2.0 + 0.3 * (k + 1);
          if (wx < riser - 0.15 || wx > riser) continue;
          ++all;
          n += m.at(x, y, 10 + 4 * (k + 1) - 1) == value ? 1 : 0;
        }
    return std::pair<std::size_t, std::size_t>{n, all};
  };
  const auto [unknown, all] = backs(carved.model, kUnknown);
  ASSERT_EQ(all, 6u * 18u * 3u);
  EXPECT_GT(unknown, all / 3) << "the steps' edges should hide the backs of the treads";
  const CompletedModel done = complete(carved.model, evidenceStations(scans));
  const auto [inferred, same] = backs(done.model, kInferredHard);
  EXPECT_GT(inferred, unknown * 8 / 10) << "of " << unknown << " hidden tread voxels";
  const CarvingEvaluation ev = evaluateCarving(done.model, *truth);
  EXPECT_EQ(ev.airInferredHard, 0u);
  EXPECT_EQ(ev.hardInferredTransparent, 0u);
}

TEST(EvidenceCompletion, FloorInferencePutsNoFloorBesideAFloorsEdge) {
  // A carved model made by hand (voxel units): floor voxels in layer 4 for y < 20, carved air above
  // them and beyond the edge, except one row of unknown voxels beyond it one layer down (y = 20,
  // z = 3): an edge's shadow, unknown under carved air. The station stands far off along the edge,
  // so that a walk from the row toward it, or away, runs along the edge and finds the floor only
  // beside itself. One floor voxel of the gallery is unknown too: a gap in its sampling. A patch of
  // lower floor in the shadow's layer, far off, makes that layer one where floor is sought.
  const GridGeometry g(Eigen::Vector3i(60, 40, 40), Eigen::Vector3d::Zero(), kS);
  VoxelModel carved(g, kTransparent);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 60; ++x)
      for (int z = 0; z <= 4; ++z) {
        if (y < 20) carved.at(x, y, z) = z == 4 ? kCarvedHard : kUnknown;
        if (y == 20 && z == 3) carved.at(x, y, z) = kUnknown;
      }
  carved.at(30, 10, 4) = kUnknown;
  for (int y = 36; y < 40; ++y)  // floor observed elsewhere at the shadow's height: a lower floor
    for (int x = 50; x < 60; ++x) carved.at(x, y, 3) = kCarvedHard;
  EvidenceStation st;
  st.name = "s";
  st.pose.position = g.origin + kS * Eigen::Vector3d(-40.5, 17.5, 34.5);
  st.sampling.elevationStepDeg = st.sampling.azimuthStepDeg = 0.2;
  st.sampling.lowestElevationDeg = -60.0;
  const CompletedModel done = complete(carved, {st}, false, true, false);
  EXPECT_EQ(done.model.at(30, 10, 4), kInferredHard) << "the gap in the gallery's floor";
  for (int x = 0; x < 60; ++x) EXPECT_EQ(done.model.at(x, 20, 3), kUnknown) << "x = " << x;
}

TEST(EvidenceCompletion, AirInferenceFillsTheGapsBetweenBeamsAndKeepsSolidsSolid) {
  // The same corridor at 2 degrees: far air is a sieve of unknown voxels between the beams. Air
  // inference makes air of those inside the beam fan; none of them is solid in the truth.
  auto truth = room(240, 60);
  truth->at(150, 30, 20) = kHard;  // a small solid in mid-air 7.5 m down the corridor, seen by the scan
  const std::vector<ScanCloud> scans = scan(truth, scanner(2.0), {{0.5, 1.5, 1.0}});
  const CarvedModel carved = carveAll(truth->geometry(), scans);
  const CompletedModel done = complete(carved.model, evidenceStations(scans), false, false, true);
  EXPECT_GT(done.stats.fanAir, 1000u);
  const CarvingEvaluation strict = evaluateCarving(carved.model, *truth);
  const CarvingEvaluation e = evaluateCarving(done.model, *truth);
  EXPECT_EQ(e.hardInferredTransparent, 0u);
  EXPECT_GT(e.airKnownFraction(), strict.airRecoveredFraction() + 0.01);
}

TEST(EvidenceCompletion, TheResultDoesNotDependOnStationOrderOrThreads) {
  auto truth = room(100, 80);
  for (int z = 2; z < 17; ++z)
    for (int y = 30; y < 50; ++y)
      for (int x = 40; x < 70; ++x) truth->at(x, y, z) = kHard;  // a table-high block between the stations
  const std::vector<ScanCloud> scans = scan(truth, scanner(1.0), {{1.0, 1.0, 1.5}, {4.0, 3.0, 1.5}, {1.2, 3.5, 1.2}});
  const CarvedModel carved = carveAll(truth->geometry(), scans);
  std::vector<EvidenceStation> st = evidenceStations(scans);
  const CompletedModel a = complete(carved.model, st, true, true, true, 1);
  std::swap(st[0], st[2]);
  std::swap(st[1], st[2]);
  const CompletedModel b = complete(carved.model, st, true, true, true, 2);
  EXPECT_EQ(a.model.values(), b.model.values());
  EXPECT_GT(a.stats.priorFloor + a.stats.inferredFloor + a.stats.fanAir, 0u);
  // Completing a completed model gives the same model: inferred classes are dropped first.
  const CompletedModel c = complete(a.model, evidenceStations(scans), true, true, true, 2);
  EXPECT_EQ(c.model.values(), a.model.values());
}

TEST(EvidenceCompletion, TheBeamMapHoldsEachCellsShortestRangeOnAnyThreadCount) {
  // One station at 1 degree in a room with a block: against a one-beam-at-a-time reference that
  // bins each beam by the map's own rule (row from -90 degrees, column from -180, rounded) and
  // keeps the shortest, the map made on 1, 2 and 3 threads is the same float for float.
  auto truth = room(60, 50);
  for (int z = 2; z < 17; ++z)
    for (int y = 20; y < 30; ++y)
      for (int x = 25; x < 40; ++x) truth->at(x, y, z) = kHard;
  const std::vector<ScanCloud> scans = scan(truth, scanner(1.0), {{1.0, 1.0, 1.5}});
  const ScanCloud& s = scans.front();
  ASSERT_GT(s.points.size(), 10000u);
  const BeamMap one = beamMapOf(s, samplingOf(scanner(1.0)), 1);
  std::vector<float> reference(one.range.size(), std::numeric_limits<float>::quiet_NaN());
  for (const Eigen::Vector3f& p : s.points) {
    const Eigen::Vector3d d = s.pose.orientation.conjugate() * (p.cast<double>() - s.pose.position);
    const double el = std::asin(std::clamp(d.z() / d.norm(), -1.0, 1.0)) * 180.0 / M_PI;
    const double az = std::atan2(d.y(), d.x()) * 180.0 / M_PI;
    const int r = std::clamp(static_cast<int>(std::lround((el + 90.0) / one.elevationStepDeg)), 0, one.rows - 1);
    const int c = static_cast<int>(std::lround((az + 180.0) / one.azimuthStepDeg)) % one.columns;
    float& cell = reference[static_cast<std::size_t>(r) * static_cast<std::size_t>(one.columns) + static_cast<std::size_t>(c)];
    const auto range = static_cast<float>(d.norm());
    if (std::isnan(cell) || range < cell) cell = range;
  }
  std::size_t filled = 0, same = 0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    filled += std::isnan(reference[i]) ? 0 : 1;
    same += (std::isnan(reference[i]) && std::isnan(one.range[i])) || reference[i] == one.range[i] ? 1 : 0;
  }
  EXPECT_GT(filled, s.points.size() / 2);
  EXPECT_EQ(same, reference.size());
  for (int threads : {2, 3}) {
    const BeamMap many = beamMapOf(s, samplingOf(scanner(1.0)), threads);
    ASSERT_EQ(many.range.size(), one.range.size());
    EXPECT_EQ(std::memcmp(many.range.data(), one.range.data(), one.range.size() * sizeof(float)), 0) << threads << " threads";
  }
}

/// The number of cells in which beamMapOf(s) at `step` degrees differs from binning every beam
/// with asin and atan2 (the nearest row and column, the shortest range per cell).
std::size_t beamMapCellsUnlikeAsinAtan2(const ScanCloud& s, double step) {
  ScanSampling sampling;
  sampling.elevationStepDeg = sampling.azimuthStepDeg = step;
  const BeamMap map = beamMapOf(s, sampling, 2);
  std::vector<float> reference(map.range.size(), std::numeric_limits<float>::quiet_NaN());
  for (const Eigen::Vector3f& p : s.points) {
    const Eigen::Vector3d d = s.pose.orientation.normalized().conjugate() * (p.cast<double>() - s.pose.position);
    const Eigen::Vector3d u = d / d.norm();
    const double el = std::asin(std::clamp(u.z(), -1.0, 1.0)) * 180.0 / M_PI, az = std::atan2(u.y(), u.x()) * 180.0 / M_PI;
    const int r = std::clamp(static_cast<int>(std::lround((el + 90.0) / map.elevationStepDeg)), 0, map.rows - 1);
    const int c = static_cast<int>(std::lround((az + 180.0) / map.azimuthStepDeg)) % map.columns;
    float& cell = reference[static_cast<std::size_t>(r) * static_cast<std::size_t>(map.columns) + static_cast<std::size_t>(c)];
    const auto range = static_cast<float>(d.norm());
    if (std::isnan(cell) || range < cell) cell = range;
  }
  std::size_t differ = 0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const bool same = (std::isnan(reference[i]) && std::isnan(map.range[i])) || reference[i] == map.range[i];
    differ += same ? 0 : 1;
  }
  return differ;
}

/// A return at elevation `el` and azimuth `az` (degrees, scanner frame) of `s`, `range` m away.
void addReturn(ScanCloud& s, double el, double az, double range) {
  const double toRad = M_PI / 180.0;
  const Eigen::Vector3d local(std::cos(el * toRad) * std::cos(az * toRad), std::cos(el * toRad) * std::sin(az * toRad),
                              std::sin(el * toRad));
  s.points.push_back((s.pose.position + (s.pose.orientation * local) * range).cast<float>());
}

/// Half a step from a lattice angle, give or take a hair of 1e-9 to 1e-4 degrees.
double nearBoundary(double angle, double step, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double hair = std::pow(10.0, -9.0 + 5.0 * unit(rng)) * (unit(rng) < 0.5 ? -1.0 : 1.0);
  return (std::round(angle / step) + 0.5) * step + hair;
}

TEST(EvidenceCompletion, TheBeamMapBinsBeamsAtCellBoundariesAsAsinAndAtan2Do) {
  // Beams on and within a hair of the cells' boundaries, and random ones, from a tilted station:
  // the map's fast arctangent must hand the near ones to asin and atan2 and bin every beam as they do.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ScanCloud s;
  s.name = "boundaries";
  s.pose = Pose::fromYawPitchRoll(Eigen::Vector3d(0.3, -0.2, 1.4), 17.0, 3.0, -2.0);
  const double step = 0.1;
  for (int i = 0; i < 200000; ++i) {
    double el = -89.0 + 178.0 * unit(rng), az = -180.0 + 360.0 * unit(rng);
    if (i % 2 == 0) {
      if (i % 4 == 0) el = nearBoundary(el, step, rng);
      else az = nearBoundary(az, step, rng);
    }
    addReturn(s, el, az, 0.5 + 20.0 * unit(rng));
  }
  EXPECT_EQ(beamMapCellsUnlikeAsinAtan2(s, step), 0u);
}

TEST(EvidenceCompletion, TheBeamMapBinsALatticeInScanOrderAsAsinAndAtan2Do) {
  // A scan in lattice order, as scanners write them (where beamMapOf finds each cell from the last
  // beams' by sign tests): rows of columns across the azimuth's wrap, with scatter of a tenth of a
  // step, every seventh beam within a hair of a boundary, one in ten missing, and the rows up to
  // the zenith. Every cell must be the one asin and atan2 give.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const double step : {0.1, 0.7}) {
    ScanCloud s;
    s.name = "lattice";
    s.pose = Pose::fromYawPitchRoll(Eigen::Vector3d(-1.0, 2.0, 1.5), -40.0, 1.0, 2.0);
    int beam = 0;
    for (double el = 60.0; el <= 90.0 + 1e-9; el += step) {
      for (double az = 150.0; az < 230.0; az += step) {
        if (unit(rng) < 0.1) continue;
        double e = el + step * 0.1 * (unit(rng) - 0.5), a = az + step * 0.1 * (unit(rng) - 0.5);
        if (++beam % 7 == 0) (beam % 2 ? e : a) = nearBoundary(beam % 2 ? e : a, step, rng);
        addReturn(s, std::min(e, 90.0), a > 180.0 ? a - 360.0 : a, 1.0 + 10.0 * unit(rng));
      }
    }
    EXPECT_EQ(beamMapCellsUnlikeAsinAtan2(s, step), 0u) << step << " degrees";
  }
}

TEST(EvidenceCompletion, ParametersAreValidated) {
  EvidenceCompletion e;
  EXPECT_THROW(e.validate(), std::logic_error);  // no input
  const VoxelModel m(GridGeometry(Eigen::Vector3i(4, 4, 4), Eigen::Vector3d::Zero(), kS), kUnknown);
  e.setInputGrid(m, ClassScheme::Model);
  EXPECT_THROW(e.validate(), std::invalid_argument);  // not a carved model
  e.setInputGrid(m, ClassScheme::Carved);
  e.setMargin(-1.0);
  try {
    e.validate();
    FAIL();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("EvidenceCompletion: parameter 'margin'"), std::string::npos) << ex.what();
  }
}

TEST(ScanSampling, EstimatedFromTheReturnsMatchesTheScannerModel) {
  // A simulated scan of a closed room: the estimate from its returns alone finds the model's steps
  // and its lowest elevation (the blind cone) within a small fraction of a step.
  auto truth = room(80, 60);
  for (const double step : {0.5, 1.0}) {
    const ScannerModel sc = scanner(step);
    std::vector<ScanCloud> scans = scan(truth, sc, {{1.7, 1.3, 1.5}});
    const ScanSampling stated = scans[0].sampling;
    EXPECT_TRUE(stated.known());
    EXPECT_FALSE(stated.estimated);
    scans[0].sampling = ScanSampling{};
    const ScanSampling est = samplingOrEstimate(scans[0]);
    ASSERT_TRUE(est.known());
    EXPECT_TRUE(est.estimated);
    EXPECT_NEAR(est.elevationStepDeg, step, 0.05 * step);
    EXPECT_NEAR(est.azimuthStepDeg, step, 0.05 * step);
    EXPECT_NEAR(est.lowestElevationDeg, stated.lowestElevationDeg, step);
    EXPECT_NEAR(est.blindConeDeg(), 30.0, step);
  }
}

TEST(ScanSampling, TheEstimateIsTheSameOnAnyThreadCount) {
  // A lattice much coarser in azimuth than in elevation (a tilting 2D scanner: the cells grow over
  // several rounds), some 90,000 returns: chunks of 65,536 go to different threads.
  auto truth = room(80, 60);
  std::vector<ScanCloud> scans = scan(truth, scanner(0.25, -60.0, 2.0), {{1.7, 1.3, 1.5}});
  ScanCloud& s = scans[0];
  ASSERT_GT(s.points.size(), 70000u);
  s.sampling = ScanSampling{};
  const ScanSampling one = estimateSampling(s, 1);
  ASSERT_TRUE(one.known());
  EXPECT_NEAR(one.azimuthStepDeg, 2.0, 0.1);
  EXPECT_NEAR(one.elevationStepDeg, 0.25, 0.0125);
  for (int threads : {2, 3}) {
    const ScanSampling many = estimateSampling(s, threads);
    EXPECT_EQ(many.elevationStepDeg, one.elevationStepDeg) << threads << " threads";
    EXPECT_EQ(many.azimuthStepDeg, one.azimuthStepDeg) << threads << " threads";
    EXPECT_EQ(many.lowestElevationDeg, one.lowestElevationDeg) << threads << " threads";
    EXPECT_EQ(many.highestElevationDeg, one.highestElevationDeg) << threads << " threads";
  }
}

}  // namespace
}  // namespace voxnav
