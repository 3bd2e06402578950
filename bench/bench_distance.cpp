/// \file bench_distance.cpp
/// \brief The distance field on the apartment: voxnav's Dijkstra over the navigable runs against
///        the paper's two-pass chamfer transform iterated until stable (the reference of the tests),
///        on the same navigable space and exit. Both give the same integers (checked here).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include <voxnav/builders/box_script.h>
#include <voxnav/io/text_file.h>
#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/navigable_space.h>

#include "../tests/navigation/reference.h"

namespace {

using namespace voxnav;

struct Apartment {
  std::shared_ptr<NavigableSpaceResult> space;
  DenseGrid<std::uint8_t> mask;
  Eigen::Vector3d exit{10.125, 5.125, 0.10};  // datasets/apartment/README.md
};

const Apartment& apartment() {
  static const Apartment a = [] {
    Apartment r;
    auto model = std::make_shared<VoxelModel>(
        rasterizeBoxes(evaluateBoxScriptFile(std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/apartment.boxes", voxnav::io::tryReadTextFile)));
    NavigableSpace nav;
    nav.setInputGrid(model);
    r.space = std::make_shared<NavigableSpaceResult>();
    nav.compute(*r.space);
    r.mask = DenseGrid<std::uint8_t>(model->geometry(), 0);
    r.space->space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
      for (int z = run.z0; z < run.z1; ++z) r.mask.at(x, y, z) = 1;
    });
    return r;
  }();
  return a;
}

DistanceFieldResult field(DistanceMetric metric) {
  DistanceField df;
  df.setInputSpace(apartment().space);
  df.setMetric(metric);
  df.addExit(apartment().exit);
  DistanceFieldResult r;
  df.compute(r);
  return r;
}

void BM_DistanceFieldChamferDijkstra(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(field(DistanceMetric::Chamfer345).distance.data());
  state.counters["navigable_voxels"] = static_cast<double>(apartment().space->space.voxelCount());
}
BENCHMARK(BM_DistanceFieldChamferDijkstra)->Unit(benchmark::kMillisecond);

void BM_DistanceFieldAccurate(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(field(DistanceMetric::Accurate).distance.data());
}
BENCHMARK(BM_DistanceFieldAccurate)->Unit(benchmark::kMillisecond);

void BM_DistanceFieldIteratedTwoPass(benchmark::State& state) {
  const DistanceFieldResult ours = field(DistanceMetric::Chamfer345);
  const Eigen::Vector3i exitVoxel = ours.exitVoxels[0];
  for (auto _ : state) {
    const DenseGrid<int> ref = reference::referenceChamfer345(apartment().mask, {exitVoxel});
    state.PauseTiming();
    // Same integers on every navigable voxel, or the comparison is void.
    ours.space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
      for (int z = run.z0; z < run.z1; ++z) {
        const int want = ref.at(x, y, z);
        const std::uint32_t got = ours.chamfer[run.first + static_cast<std::uint32_t>(z - run.z0)];
        const bool same = want == reference::kChamferInf ? got == std::numeric_limits<std::uint32_t>::max()
                                                         : got == static_cast<std::uint32_t>(want);
        if (!same) {
          std::fprintf(stderr, "bench_distance: fields differ at %d %d %d\n", x, y, z);
          std::abort();
        }
      }
    });
    state.ResumeTiming();
  }
}
BENCHMARK(BM_DistanceFieldIteratedTwoPass)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
