/// \file bench_carving.cpp
/// \brief Three-class carving of the apartment's seven simulated scans, side by side with OctoMap,
///        at the demo's density and at a terrestrial scanner's.
///
/// Input: the apartment (datasets/apartment/apartment.boxes, 5 cm), scanned from its seven stations
/// (datasets/apartment/stations.csv) through a VoxelScene, with the demo scanner (720 x 301 beams,
/// 0.5 degrees, 0.3-30 m: every beam ends on a voxel face; benchmark argument density 0) or the
/// terrestrial one (3600 x 1800 beams, 0.1 degrees, 0.5-120 m, 2 mm range noise: 45.4 M beams;
/// density 1). The same returns and scanner positions go to
///  - voxnav::ThreeClassCarver (a dense grid, misses ignored) with the walk (method 0) and with the
///    projection (method 1), on 1 and 2 threads, and
///  - octomap::OcTree(0.05)::insertPointCloud(cloud, origin) (OctoMap 1.9.7 from Debian's
///    liboctomap-dev, its defaults: no maximum range, no lazy evaluation, no discretization),
///    single-threaded as Debian builds it (no OpenMP).
/// Each benchmark carves all seven scans into a fresh grid / tree; the counter "beams/s" is beams
/// per wall-clock second.
///
/// Before the benchmarks the program prints a report (skip it with --no-report, or run only it
/// with --report-only):
///  1. the agreement of the two classifications on one scan (station `ground_hall`): over the
///     voxels either of them touched (ours transparent or hard; OctoMap's known leaves, expanded to
///     5 cm), the share where both say the same (free = transparent, occupied = hard); for one scan
///     OctoMap's update also prefers occupied, so the two rules are the same and what differs is the
///     ray traversal (OctoMap leaves the end cell out of the free walk and walks in float);
///  2. peak memory of each carving of the seven scans, each in a forked child (bench_memory.h).

#include <benchmark/benchmark.h>

#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <voxnav/builders/box_script.h>
#include <voxnav/io/text_file.h>
#include <voxnav/carving/three_class_carver.h>
#include <voxnav/core/memory.h>
#include <voxnav/io/stations.h>
#include <voxnav/simulation/scan_simulator.h>
#include <voxnav/simulation/voxel_scene.h>

#include "bench_memory.h"

namespace {

using voxnav::CarvedModel;
using voxnav::ScanCloud;
using voxnav::ScanCloudConstPtr;

struct Input {
  std::shared_ptr<const voxnav::VoxelModel> model;
  std::vector<ScanCloudConstPtr> scans;
  std::size_t beams = 0, returns = 0;
};

Input makeInput(int density) {
  Input r;
  const std::string dir = std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/";
  r.model = std::make_shared<const voxnav::VoxelModel>(
      voxnav::rasterizeBoxes(voxnav::evaluateBoxScriptFile(dir + "apartment.boxes", voxnav::io::tryReadTextFile)));
  voxnav::ScanSimulator sim;
  sim.setScene(std::make_shared<voxnav::VoxelScene>(r.model, voxnav::ClassScheme::Model));
  sim.setScanner(density == 0 ? voxnav::ScannerModel::demo() : voxnav::ScannerModel::terrestrial());
  for (const voxnav::Station& st : voxnav::io::readStations(dir + "stations.csv")) {
    voxnav::ScanResult res;
    sim.simulate(st, res);
    auto cloud = std::make_shared<ScanCloud>(voxnav::scanCloudFrom(res));
    r.beams += cloud->beams();
    r.returns += cloud->points.size();
    r.scans.push_back(std::move(cloud));
  }
  return r;
}

/// The seven scans with the demo scanner (density 0) or the terrestrial one (density 1), made once.
const Input& input(int density = 0) {
  static std::unique_ptr<Input> made[2];
  if (!made[density]) made[density] = std::make_unique<Input>(makeInput(density));
  return *made[density];
}

CarvedModel carveAll(const Input& in, int threads, std::size_t count,
                     voxnav::CarvingMethod method = voxnav::CarvingMethod::Walk) {
  voxnav::ThreeClassCarver carver;
  carver.setGeometry(in.model->geometry());
  carver.setThreads(threads);
  carver.setMethod(method);
  carver.setInputScans(std::vector<ScanCloudConstPtr>(in.scans.begin(), in.scans.begin() + static_cast<long>(count)));
  CarvedModel out;
  carver.compute(out);
  return out;
}

std::unique_ptr<octomap::OcTree> octomapAll(const Input& in, std::size_t count) {
  auto tree = std::make_unique<octomap::OcTree>(in.model->geometry().voxelSize);
  for (std::size_t s = 0; s < count; ++s) {
    octomap::Pointcloud cloud;
    cloud.reserve(in.scans[s]->points.size());
    for (const Eigen::Vector3f& p : in.scans[s]->points) cloud.push_back(p.x(), p.y(), p.z());
    const Eigen::Vector3f o = in.scans[s]->origin();
    tree->insertPointCloud(cloud, octomap::point3d(o.x(), o.y(), o.z()));
  }
  return tree;
}

/// Arguments: method (0 walk, 1 projection), threads, density (0 demo, 1 terrestrial).
void BM_CarveSevenScans(benchmark::State& state) {
  const Input& in = input(static_cast<int>(state.range(2)));
  const auto method = state.range(0) == 0 ? voxnav::CarvingMethod::Walk : voxnav::CarvingMethod::Projection;
  const int threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    CarvedModel c = carveAll(in, threads, in.scans.size(), method);
    benchmark::DoNotOptimize(c.model.data());
  }
  state.counters["beams/s"] =
      benchmark::Counter(static_cast<double>(in.returns) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CarveSevenScans)
    ->ArgNames({"method", "threads", "density"})
    ->ArgsProduct({{0, 1}, {1, 2}, {0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_CarveSevenScans)
    ->ArgNames({"method", "threads", "density"})
    ->ArgsProduct({{0, 1}, {2}, {1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);

/// Argument: density (0 demo, 1 terrestrial).
void BM_OctoMapSevenScans(benchmark::State& state) {
  const Input& in = input(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto tree = octomapAll(in, in.scans.size());
    benchmark::DoNotOptimize(tree.get());
  }
  state.counters["beams/s"] =
      benchmark::Counter(static_cast<double>(in.returns) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OctoMapSevenScans)->ArgName("density")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(3);

/// The agreement report of the file comment, on scan `index`.
void agreementReport(const Input& in, std::size_t index) {
  CarvedModel ours;
  {
    voxnav::ThreeClassCarver carver;
    carver.setGeometry(in.model->geometry());
    carver.setInputScan(in.scans[index]);
    carver.compute(ours);
  }
  Input one;
  one.model = in.model;
  one.scans = {in.scans[index]};
  const auto tree = octomapAll(one, 1);
  const voxnav::GridGeometry& g = in.model->geometry();
  // OctoMap's class per voxel of our grid: 0 untouched, 1 free, 2 occupied.
  voxnav::VoxelModel octo(g, 0);
  std::size_t outsideGrid = 0;
  const double s = g.voxelSize;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    const std::uint8_t cls = tree->isNodeOccupied(*it) ? 2 : 1;
    const double size = it.getSize();
    const int n = static_cast<int>(std::lround(size / s));
    const octomap::point3d c = it.getCoordinate();
    const Eigen::Vector3d lo(c.x() - size / 2 + s / 2, c.y() - size / 2 + s / 2, c.z() - size / 2 + s / 2);
    for (int dz = 0; dz < n; ++dz)
      for (int dy = 0; dy < n; ++dy)
        for (int dx = 0; dx < n; ++dx) {
          const Eigen::Vector3i v = g.voxelOf(lo + Eigen::Vector3d(dx, dy, dz) * s);
          if (g.contains(v)) octo.at(v) = cls; else ++outsideGrid;
        }
  }
  std::size_t either = 0, same = 0, bothHard = 0, oursOnly = 0, octoOnly = 0, hardVsFree = 0, freeVsHard = 0;
  for (std::size_t i = 0; i < octo.size(); ++i) {
    const std::uint8_t a = ours.model[i], b = octo[i];
    if (a == voxnav::kUnknown && b == 0) continue;
    ++either;
    if (a == b) {
      ++same;
      bothHard += a == voxnav::kCarvedHard ? 1 : 0;
    } else if (b == 0) {
      ++oursOnly;
    } else if (a == voxnav::kUnknown) {
      ++octoOnly;
    } else if (a == voxnav::kCarvedHard) {
      ++hardVsFree;
    } else {
      ++freeVsHard;
    }
  }
  std::printf("Agreement on one scan (%s, %zu returns): %zu voxels touched by either, %.2f %% the same class\n",
              in.scans[index]->name.c_str(), in.scans[index]->points.size(), either,
              100.0 * static_cast<double>(same) / static_cast<double>(either));
  std::printf("  both hard/occupied %zu; ours only %zu; OctoMap only %zu; ours hard, OctoMap free %zu; ours "
              "transparent, OctoMap occupied %zu; OctoMap voxels outside the grid %zu\n",
              bothHard, oursOnly, octoOnly, hardVsFree, freeVsHard, outsideGrid);
}

/// The walk against the projection on the same scans: the voxels in which they differ (docs/carving.md).
void methodReport(int density) {
  const Input& in = input(density);
  const auto t0 = std::chrono::steady_clock::now();
  const CarvedModel walk = carveAll(in, 2, in.scans.size(), voxnav::CarvingMethod::Walk);
  const auto t1 = std::chrono::steady_clock::now();
  const CarvedModel projected = carveAll(in, 2, in.scans.size(), voxnav::CarvingMethod::Projection);
  const auto t2 = std::chrono::steady_clock::now();
  std::size_t differ = 0, walkOnly = 0;
  for (std::size_t i = 0; i < walk.model.size(); ++i) {
    if (walk.model[i] == projected.model[i]) continue;
    ++differ;
    walkOnly += walk.model[i] > projected.model[i] ? 1 : 0;
  }
  const voxnav::ClassCounts n = voxnav::countClasses(walk.model);
  std::printf("%s scanner, %zu beams: walk %.3f s (%zu voxel visits), projection %.3f s (%zu voxels asked, %zu "
              "tests); %zu of %zu transparent voxels differ (%zu transparent in the walk only)\n",
              density == 0 ? "demo" : "terrestrial", in.beams, std::chrono::duration<double>(t1 - t0).count(),
              walk.stats.voxelSteps, std::chrono::duration<double>(t2 - t1).count(), projected.stats.voxelsAsked,
              projected.stats.voxelTests, differ, n.transparent, walkOnly);
}

void memoryReport(const Input& in) {
  std::printf("Peak memory, carving all %zu scans (%zu returns; each line a forked child):\n", in.scans.size(), in.returns);
  using voxnav::bench::inChild;
  inChild("bench_carving", [&] {
    const std::size_t before = voxnav::bench::residentBytes();
    const bool reset = voxnav::bench::resetPeakResident();
    const auto t0 = std::chrono::steady_clock::now();
    const CarvedModel c = carveAll(in, 2, in.scans.size());
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  voxnav ThreeClassCarver (2 threads): resident before %.1f MB, peak %.1f MB (+%.1f MB)%s, %.3f s\n",
                static_cast<double>(before) / 1048576.0, static_cast<double>(voxnav::peakResidentBytes()) / 1048576.0,
                (static_cast<double>(voxnav::peakResidentBytes()) - static_cast<double>(before)) / 1048576.0,
                reset ? "" : " [peak not reset]", sec);
  });
  inChild("bench_carving", [&] {
    const std::size_t before = voxnav::bench::residentBytes();
    const bool reset = voxnav::bench::resetPeakResident();
    const auto t0 = std::chrono::steady_clock::now();
    const auto tree = octomapAll(in, in.scans.size());
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  OctoMap OcTree::insertPointCloud: resident before %.1f MB, peak %.1f MB (+%.1f MB)%s, %.3f s, "
                "tree %.1f MB (memoryUsage), %zu leaves\n",
                static_cast<double>(before) / 1048576.0, static_cast<double>(voxnav::peakResidentBytes()) / 1048576.0,
                (static_cast<double>(voxnav::peakResidentBytes()) - static_cast<double>(before)) / 1048576.0,
                reset ? "" : " [peak not reset]", sec, static_cast<double>(tree->memoryUsage()) / 1048576.0,
                tree->getNumLeafNodes());
  });
}

}  // namespace

int main(int argc, char** argv) {
  voxnav::retainFreedMemory();  // as voxnav's main does (memory.h)
  voxnav::bench::ReportFlags flags = voxnav::bench::parseReportFlags(argc, argv);
  const bool report = flags.report, benchmarks = flags.benchmarks;
  std::vector<char*>& rest = flags.rest;
  const Input& in = input();
  const CarvedModel probe = carveAll(in, 2, in.scans.size());
  std::printf("apartment %s; %zu scans, %zu beams, %zu returns; %zu voxel visits (%.1f per return)\n",
              in.model->geometry().describe().c_str(), in.scans.size(), in.beams, in.returns,
              probe.stats.voxelSteps, static_cast<double>(probe.stats.voxelSteps) / static_cast<double>(in.returns));
  if (report) {
    agreementReport(in, 1);
    memoryReport(in);
    methodReport(0);
    methodReport(1);
  }
  if (!benchmarks) return 0;
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
