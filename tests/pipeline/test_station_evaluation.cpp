// pipeline::evaluateStations: incremental carving compared per station count, the same as carving
// all scans at once and comparing once.

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include <voxnav/carving/three_class_carver.h>
#include <voxnav/pipeline/carving_study.h>
#include <voxnav/pipeline/station_evaluation.h>
#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/simulation/scan_simulator.h>
#include <voxnav/simulation/voxel_scene.h>

#include "worlds.h"

using namespace voxnav;

namespace {

/// Two stations 1.6 m up in `truth`, simulated with `scanner` on demand (a pipeline::ScanSource).
struct TwoStations {
  VoxelScene scene;
  ScanSimulator sim;
  std::vector<Station> stations{2};
  TwoStations(std::shared_ptr<const VoxelModel> truth, const ScannerModel& scanner) : scene(std::move(truth), ClassScheme::Model) {
    sim.setScene(scene);
    sim.setScanner(scanner);
    stations[0].pose.position = {1.05, 1.05, 1.6};
    stations[1].pose.position = {3.05, 0.95, 1.6};
  }
  ScanCloud operator()(std::size_t k) const {
    ScanResult r;
    sim.simulate(stations[k], r);
    return scanCloudFrom(r);
  }
};

}  // namespace

TEST(EvaluateStations, StepsAgreeWithCarvingEverythingAtOnce) {
  auto truth = std::make_shared<const VoxelModel>(test::room());
  ScannerModel sc = ScannerModel::demo();
  sc.azimuthStepDeg = 1.0;
  sc.columns = 360;
  sc.elevationStepDeg = 1.0;
  sc.rows = 181;  // 90 .. -90
  const TwoStations two(truth, sc);
  const std::vector<Station>& stations = two.stations;
  auto scan = [&](std::size_t k) { return two(k); };
  pipeline::StationEvaluationSettings strict;  // the paper's rule on the truth's own grid
  strict.stationPrior = strict.floorInference = strict.airInference = false;
  strict.padding = 0;
  const pipeline::StationEvaluation ev = pipeline::evaluateStations(*truth, stations.size(), scan, strict);
  ASSERT_EQ(ev.rows.size(), 2u);
  EXPECT_EQ(ev.rows[0].stations, 1u);
  EXPECT_EQ(ev.rows[1].stations, 2u);
  EXPECT_GE(ev.rows[1].floors.common, ev.rows[0].floors.common);  // a scan only adds evidence

  std::vector<ScanCloud> clouds{scan(0), scan(1)};
  ThreeClassCarver carver;
  carver.setGeometry(truth->geometry());
  carver.setMissPolicy(MissPolicy::CarveToMaxRange);
  carver.setInputScans(clouds);
  CarvedModel all;
  carver.compute(all);
  EXPECT_TRUE(std::equal(all.model.data(), all.model.data() + all.model.size(), ev.carved.model.data()));
  const pipeline::TruthComparison cmp = pipeline::compareWithTruth(all.model, *truth);
  EXPECT_EQ(ev.rows[1].floors.common, cmp.floors.common);
  EXPECT_EQ(ev.rows[1].floors.found, cmp.floors.found);
  EXPECT_EQ(ev.rows[1].floors.truth, cmp.floors.truth);
  EXPECT_GT(ev.rows[1].floors.iou(), 0.5);
  EXPECT_DOUBLE_EQ(ev.rows[1].floors.precision(), 1.0);
}

TEST(EvaluateStations, TheEvidenceRecoversMoreFloorAndNothingFalse) {
  // The same room, walled, and stations with the demo scanner's blind cone (elevation 90 .. -60):
  // strict, the floor under the first station is unknown (the second sees it: one station only);
  // with the evidence (the default) it is inferred, on a grid padded by the doorway padding, and
  // the navigable floor grows without a false voxel.
  VoxelModel walled = test::room();
  test::box(walled, {0, 0, 1}, {40, 1, 27});
  test::box(walled, {0, 19, 1}, {40, 20, 27});
  test::box(walled, {0, 0, 1}, {1, 20, 27});
  test::box(walled, {39, 0, 1}, {40, 20, 27});
  auto truth = std::make_shared<const VoxelModel>(std::move(walled));
  const TwoStations two(truth, ScannerModel::demo());
  auto scan = [&](std::size_t k) { return two(k); };
  pipeline::StationEvaluationSettings strict;
  strict.stationPrior = strict.floorInference = strict.airInference = false;
  const pipeline::StationEvaluation a = pipeline::evaluateStations(*truth, 1, scan, strict);
  const pipeline::StationEvaluation b = pipeline::evaluateStations(*truth, 1, scan);
  EXPECT_EQ(a.padding, b.padding);
  EXPECT_GT(b.padding, 0);
  EXPECT_EQ(b.carved.model.geometry(), a.carved.model.geometry());
  EXPECT_GT(b.rows.back().floors.common, a.rows.back().floors.common);
  EXPECT_DOUBLE_EQ(b.rows.back().floors.precision(), 1.0);
  EXPECT_GT(b.completed.stats.priorFloor, 0u);
}

TEST(CompleteByCarving, AddsTheCandidateThatRecoversTheRoomTheStationsMissed) {
  // Two 4 x 2 m rooms of 10 cm voxels joined by a 0.9 m door, walled, no ceiling; one station in
  // the first room sees little of the second through the door. Of three candidates, one in the
  // first room and two in the second, the completion carves those that rank and adds one in the
  // second room: the carved floor IoU rises by far more than minGain, to what evaluating the two
  // stations gives. With the target already met, or a gain no station can give, nothing is added.
  VoxelModel m(GridGeometry({80, 20, 27}, {0, 0, 0}, test::kVoxel), kAir);
  test::box(m, {0, 0, 0}, {80, 20, 1});
  test::box(m, {0, 0, 1}, {80, 1, 27});
  test::box(m, {0, 19, 1}, {80, 20, 27});
  test::box(m, {0, 0, 1}, {1, 20, 27});
  test::box(m, {79, 0, 1}, {80, 20, 27});
  test::box(m, {40, 1, 1}, {41, 19, 27});
  test::box(m, {40, 5, 1}, {41, 14, 22}, kAir);  // the door: 0.9 m wide, 2.1 m high
  auto truth = std::make_shared<const VoxelModel>(std::move(m));
  ScannerModel sc = ScannerModel::demo();
  sc.azimuthStepDeg = sc.elevationStepDeg = 2.0;
  sc.columns = 180;
  sc.rows = 76;  // 90 .. -60
  VoxelScene scene(truth, ClassScheme::Model);
  ScanSimulator sim;
  sim.setScene(scene);
  sim.setScanner(sc);
  auto simulate = [&](const Eigen::Vector3d& p) {
    Station st;
    st.pose.position = p;
    ScanResult r;
    sim.simulate(st, r);
    return scanCloudFrom(r);
  };
  const Eigen::Vector3d planned(1.05, 1.05, 1.6);
  const std::vector<Eigen::Vector3d> candidates = {{2.55, 0.95, 1.6}, {6.05, 0.95, 1.6}, {7.45, 1.05, 1.6}};
  std::size_t simulated = 0;
  auto plan = [&](std::size_t) { return simulate(planned); };
  auto candidate = [&](std::size_t c) {
    ++simulated;
    return simulate(candidates[c]);
  };
  pipeline::StationEvaluationSettings es;
  es.keepAt = Eigen::Vector3d(1.05, 1.05, 0.1);
  pipeline::CarvedCompletionSettings cs;
  cs.targetIoU = 0.95;
  cs.maxAdded = 1;
  const pipeline::CarvedCompletion done = pipeline::completeByCarving(*truth, 1, plan, candidates, candidate, es, cs);
  ASSERT_EQ(done.added.size(), 1u);
  EXPECT_NE(done.added[0], 0u) << "a candidate in the second room";
  EXPECT_GE(done.trials, 2u);
  EXPECT_EQ(simulated, done.trials) << "each candidate tried is simulated once";
  EXPECT_LT(done.iouBefore, 0.7);
  EXPECT_GT(done.iouAfter, done.iouBefore + 0.25);
  ASSERT_EQ(done.iou.size(), 1u);
  EXPECT_DOUBLE_EQ(done.iou[0], done.iouAfter);
  // The same with the first station and the added one evaluated: the same IoU.
  const pipeline::StationEvaluation ev = pipeline::evaluateStations(
      *truth, 2, [&](std::size_t k) { return k == 0 ? simulate(planned) : simulate(candidates[done.added[0]]); }, es);
  EXPECT_DOUBLE_EQ(ev.rows.back().floors.iou(), done.iouAfter);

  cs.targetIoU = done.iouBefore;  // met already
  EXPECT_TRUE(pipeline::completeByCarving(*truth, 1, plan, candidates, candidate, es, cs).added.empty());
  cs.targetIoU = 0.95;
  cs.minGain = 0.9;  // no station adds that much
  const pipeline::CarvedCompletion none = pipeline::completeByCarving(*truth, 1, plan, candidates, candidate, es, cs);
  EXPECT_TRUE(none.added.empty());
  EXPECT_DOUBLE_EQ(none.iouAfter, none.iouBefore);
}
