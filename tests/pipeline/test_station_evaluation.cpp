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

TEST(EvaluateStations, StepsAgreeWithCarvingEverythingAtOnce) {
  auto truth = std::make_shared<const VoxelModel>(test::room());
  VoxelScene scene(truth, ClassScheme::Model);
  ScannerModel sc = ScannerModel::demo();
  sc.azimuthStepDeg = 1.0;
  sc.columns = 360;
  sc.elevationStepDeg = 1.0;
  sc.rows = 181;  // 90 .. -90
  ScanSimulator sim;
  sim.setScene(scene);
  sim.setScanner(sc);
  std::vector<Station> stations(2);
  stations[0].pose.position = {1.05, 1.05, 1.6};
  stations[1].pose.position = {3.05, 0.95, 1.6};
  auto scan = [&](std::size_t k) {
    ScanResult r;
    sim.simulate(stations[k], r);
    return scanCloudFrom(r);
  };
  const pipeline::StationEvaluation ev = pipeline::evaluateStations(*truth, stations.size(), scan);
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
