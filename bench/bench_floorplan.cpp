/// \file bench_floorplan.cpp
/// \brief Building a model from floor plan images: the office of datasets/office (the paper's
///        Arboretum Professional Centre at 4.572 cm: 519 x 674 x 196 voxels from 1557 x 2022 pixel
///        images) when it is there, and always a synthetic two-storey plan of the same size.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>

#include <voxnav/builders/floorplan.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/text_file.h>

namespace {

const std::string kOffice = std::string(VOXNAV_SOURCE_DIR) + "/datasets/office/office.json";

/// Whole build from the files: decoding the PNGs and filling the grid.
void BM_OfficeBuildFromFiles(benchmark::State& state) {
  if (!std::filesystem::exists(kOffice)) {
    state.SkipWithError("datasets/office/office.json is not there");
    return;
  }
  for (auto _ : state) {
    voxnav::FloorplanBuilder b;
    b.setInputFile(kOffice, voxnav::io::tryReadTextFile);
    b.setImageReader(voxnav::io::readGreyImage);
    voxnav::VoxelModel m;
    b.compute(m);
    benchmark::DoNotOptimize(m.data());
    state.counters["voxels"] = static_cast<double>(m.geometry().voxelCount());
  }
}
BENCHMARK(BM_OfficeBuildFromFiles)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The same with the images decoded once beforehand: the reduction and the fill alone.
void BM_OfficeBuildFromMemory(benchmark::State& state) {
  if (!std::filesystem::exists(kOffice)) {
    state.SkipWithError("datasets/office/office.json is not there");
    return;
  }
  const voxnav::FloorplanConfig c = voxnav::readFloorplanConfig(kOffice, voxnav::io::tryReadTextFile);
  std::map<std::string, voxnav::GreyImage> images;
  for (const auto& f : c.imageFiles()) images[f] = voxnav::io::readGreyImage(f);
  for (auto _ : state) {
    voxnav::VoxelModel m = voxnav::buildFloorplanModel(c, [&](const std::string& p) { return images.at(p); });
    benchmark::DoNotOptimize(m.data());
  }
}
BENCHMARK(BM_OfficeBuildFromMemory)->Unit(benchmark::kMillisecond)->UseRealTime();

/// A synthetic plan of the office's size: 1557 x 2022 pixels, 20 px/ft reduced by 3, four slabs
/// (3.7 m apart) with a 12-step stair each and three storeys of walls on a 3 m grid of rooms.
void BM_SyntheticBuildFromMemory(benchmark::State& state) {
  const int w = 1557, h = 2022;
  voxnav::FloorplanConfig c;
  c.pixelsPerMetre = 20 / 0.3048;
  c.downscale = 3;
  std::map<std::string, voxnav::GreyImage> images;
  voxnav::GreyImage slab(w, h, 0), walls(w, h, 255);
  for (int k = 1; k <= 12; ++k)
    for (int r = 300; r < 380; ++r)
      for (int col = 200 + 18 * (k - 1); col < 200 + 18 * k; ++col) slab.at(col, r) = static_cast<std::uint8_t>(16 * k);
  for (int r = 0; r < h; ++r)
    for (int col = 0; col < w; ++col)
      if (col % 197 < 12 || r % 197 < 12) walls.at(col, r) = 0;
  images["slab"] = slab;
  images["walls"] = walls;
  for (int i = 0; i < 4; ++i) {
    voxnav::FloorplanSlab s{"slab", 0.3 + 3.7 * i, 0.3, {}};
    for (int k = 1; k <= 12; ++k) s.steps[16 * k] = 0.3 * k;
    c.slabs.push_back(s);
    if (i < 3) c.storeys.push_back({"walls", i, 3.4});
  }
  for (auto _ : state) {
    voxnav::VoxelModel m = voxnav::buildFloorplanModel(c, [&](const std::string& p) { return images.at(p); });
    benchmark::DoNotOptimize(m.data());
    state.counters["voxels"] = static_cast<double>(m.geometry().voxelCount());
  }
}
BENCHMARK(BM_SyntheticBuildFromMemory)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
