/// \file bench_build.cpp
/// \brief Building the apartment from its box script: parse + evaluate, and rasterize.

#include <benchmark/benchmark.h>

#include <string>

#include <voxnav/builders/box_script.h>
#include <voxnav/io/text_file.h>

namespace {

const std::string kScript = std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/apartment.boxes";

void BM_ApartmentEvaluate(benchmark::State& state) {
  for (auto _ : state) {
    voxnav::BoxProgram p = voxnav::evaluateBoxScriptFile(kScript, voxnav::io::tryReadTextFile);
    benchmark::DoNotOptimize(p.operations.data());
  }
}
BENCHMARK(BM_ApartmentEvaluate)->Unit(benchmark::kMillisecond);

void BM_ApartmentRasterize(benchmark::State& state) {
  const voxnav::BoxProgram p = voxnav::evaluateBoxScriptFile(kScript, voxnav::io::tryReadTextFile);
  for (auto _ : state) {
    voxnav::VoxelModel m = voxnav::rasterizeBoxes(p);
    benchmark::DoNotOptimize(m.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * p.geometry.voxelCount()));
}
BENCHMARK(BM_ApartmentRasterize)->Unit(benchmark::kMillisecond);

void BM_ApartmentBuild(benchmark::State& state) {
  for (auto _ : state) {
    voxnav::BoxScriptBuilder b;
    b.setInputFile(kScript, voxnav::io::tryReadTextFile);
    voxnav::VoxelModel m;
    b.compute(m);
    benchmark::DoNotOptimize(m.data());
  }
}
BENCHMARK(BM_ApartmentBuild)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
