/// \file bench_render.cpp
/// \brief Rendering the apartment: the oblique view (1600 px), a plan cut and the height map.

#include <benchmark/benchmark.h>

#include <string>

#include <voxnav/builders/box_script.h>
#include <voxnav/io/text_file.h>
#include <voxnav/render/render.h>

namespace {

const voxnav::VoxelModel& apartment() {
  static const voxnav::VoxelModel m =
      voxnav::rasterizeBoxes(voxnav::evaluateBoxScriptFile(std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/apartment.boxes", voxnav::io::tryReadTextFile));
  return m;
}

void BM_RenderObliqueApartment(benchmark::State& state) {
  voxnav::ObliqueView v;
  v.maxZ = state.range(0) == 0 ? INFINITY : 3.7;
  for (auto _ : state) benchmark::DoNotOptimize(voxnav::renderOblique(apartment(), voxnav::ClassScheme::Model, v).pixels.data());
}
BENCHMARK(BM_RenderObliqueApartment)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_RenderPlanCutApartment(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(voxnav::renderPlanCut(apartment(), voxnav::ClassScheme::Model, 3.7).pixels.data());
}
BENCHMARK(BM_RenderPlanCutApartment)->Unit(benchmark::kMillisecond);

void BM_RenderHeightMapApartment(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(voxnav::renderHeightMap(apartment(), voxnav::ClassScheme::Model).pixels.data());
}
BENCHMARK(BM_RenderHeightMapApartment)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
