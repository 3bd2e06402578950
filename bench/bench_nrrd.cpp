// NRRD write and read throughput on an office-size model.
//
// The grid is 519 x 674 x 196 uint8 voxels of 5 cm (26 x 34 x 9.8 m, 68.6 MB), filled like a
// building rather than noise: three storeys of 30 cm slabs every 3 m, 30 cm outer walls, 15 cm
// partitions every 4 m (x) and 6 m (y) with a 1 x 2.1 m door in every wall segment, and desks.
// That gives gzip realistic work (long runs, repeated structure). Throughput is reported as
// decoded grid bytes per wall-clock second (state.SetBytesProcessed, UseRealTime: I/O time is
// what a user waits for), plus the file size as a counter.
// Files go to /tmp and are removed at the end.
//
// Run: bench_nrrd --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <voxnav/io/nrrd.h>

using namespace voxnav;
using namespace voxnav::io;

namespace {

void box(VoxelModel& m, int x0, int y0, int z0, int x1, int y1, int z1, std::uint8_t v) {
  const Eigen::Vector3i d = m.dims();
  for (int z = std::max(z0, 0); z < std::min(z1, d.z()); ++z)
    for (int y = std::max(y0, 0); y < std::min(y1, d.y()); ++y)
      for (int x = std::max(x0, 0); x < std::min(x1, d.x()); ++x) m.at(x, y, z) = v;
}

const VoxelModel& officeModel() {
  static const VoxelModel model = [] {
    const int nx = 519, ny = 674, nz = 196;
    VoxelModel m(GridGeometry({nx, ny, nz}, {0, 0, 0}, 0.05), kAir);
    const int storey = 60, slab = 6, outer = 6, wall = 3, door = 20, doorHeight = 42;
    for (int z0 = 0; z0 < nz; z0 += storey) box(m, 0, 0, z0, nx, ny, z0 + slab, kHard);  // slabs
    box(m, 0, 0, 0, outer, ny, nz, kHard);
    box(m, nx - outer, 0, 0, nx, ny, nz, kHard);
    box(m, 0, 0, 0, nx, outer, nz, kHard);
    box(m, 0, ny - outer, 0, nx, ny, nz, kHard);
    for (int z0 = 0; z0 < nz; z0 += storey) {
      const int floor = z0 + slab, ceiling = std::min(z0 + storey, nz);
      for (int x = 80; x < nx - outer; x += 80) {  // partitions across x, a door per room
        box(m, x, 0, floor, x + wall, ny, ceiling, kHard);
        for (int y = 50; y + door < ny; y += 120) box(m, x, y, floor, x + wall, y + door, floor + doorHeight, kAir);
      }
      for (int y = 120; y < ny - outer; y += 120) {  // partitions across y
        box(m, 0, y, floor, nx, y + wall, ceiling, kHard);
        for (int x = 30; x + door < nx; x += 80) box(m, x, y, floor, x + door, y + wall, floor + doorHeight, kAir);
      }
      for (int x = 20; x + 32 < nx; x += 80)  // desks: 1.6 x 0.8 m tops at 0.75 m on two legs
        for (int y = 30; y + 16 < ny; y += 60) {
          box(m, x, y, floor + 14, x + 32, y + 16, floor + 15, kHard);
          box(m, x, y, floor, x + 1, y + 16, floor + 14, kHard);
          box(m, x + 31, y, floor, x + 32, y + 16, floor + 14, kHard);
        }
    }
    return m;
  }();
  return model;
}

std::string benchPath(NrrdEncoding enc) {
  return (std::filesystem::temp_directory_path() /
          ("voxnav_bench_nrrd_" + std::to_string(::getpid()) + "_" + nrrdEncodingName(enc) + ".nrrd"))
      .string();
}

void setCounters(benchmark::State& state, const std::string& path) {
  const auto& m = officeModel();
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(m.size()));
  state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  state.counters["hard_pct"] = 100.0 * static_cast<double>(m.count(kHard)) / static_cast<double>(m.size());
}

void BM_NrrdWrite(benchmark::State& state, NrrdEncoding enc) {
  const auto& m = officeModel();
  const std::string path = benchPath(enc);
  for (auto _ : state) writeNrrd(path, m, {{kClassesKey, classSchemeName(ClassScheme::Model)}}, enc);
  setCounters(state, path);
  std::filesystem::remove(path);
}

void BM_NrrdRead(benchmark::State& state, NrrdEncoding enc) {
  const auto& m = officeModel();
  const std::string path = benchPath(enc);
  writeNrrd(path, m, {}, enc);
  for (auto _ : state) {
    VoxelModel back = readNrrd<std::uint8_t>(path);
    benchmark::DoNotOptimize(back.data());
  }
  setCounters(state, path);
  std::filesystem::remove(path);
}

}  // namespace

BENCHMARK_CAPTURE(BM_NrrdWrite, raw, NrrdEncoding::Raw)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();
BENCHMARK_CAPTURE(BM_NrrdRead, raw, NrrdEncoding::Raw)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();
BENCHMARK_CAPTURE(BM_NrrdWrite, gzip, NrrdEncoding::Gzip)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();
BENCHMARK_CAPTURE(BM_NrrdRead, gzip, NrrdEncoding::Gzip)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();
