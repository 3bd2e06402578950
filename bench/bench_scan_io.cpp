// Scan file throughput: PCD (ascii, binary, binary_compressed), PLY (ascii, binary little- and
// big-endian), E57 (single-precision cartesian) and PTX, read and written by voxnav's io module,
// against PCL 1.13's own loadPCDFile / savePCDFile* and PLYWriter / loadPLYFile on the same file.
//
// The scan is a full-size terrestrial one made in memory (tests/io/full_scan.h: 3600 x 1800
// beams, 6.48 M points, NaN misses). Throughput is the file's size per wall-clock second
// (SetBytesProcessed, UseRealTime), files in /tmp (page cache: what a re-read costs, and what a
// write costs before the kernel flushes it). PCL reads into a pcl::PointCloud<pcl::PointXYZ>
// (what voxnav did before, through PCLPointCloud2), PCL writes from one prepared beforehand. At
// the end a table gives ours / PCL per format and direction.
//
// Run: cmake --preset bench && cmake --build --preset bench -j2 --target bench_scan_io &&
//      build/release/bench/bench_scan_io

#include <benchmark/benchmark.h>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "../tests/io/full_scan.h"

#include <voxnav/io/cloud_export.h>
#include <voxnav/io/e57.h>
#include <voxnav/io/organised_cloud.h>
#include <voxnav/io/ptx.h>
#include <voxnav/sensor/scan_cloud.h>

using namespace voxnav;
using namespace voxnav::io;

namespace {

const ScanResult& scan() {
  static const ScanResult s = test::fullSizeScan();
  return s;
}

const pcl::PointCloud<pcl::PointXYZ>& pclCloud() {
  static const pcl::PointCloud<pcl::PointXYZ> c = [] {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    const ScanResult& s = scan();
    cloud.resize(s.points.size());
    for (std::size_t i = 0; i < s.points.size(); ++i) cloud[i].x = s.points[i].x(), cloud[i].y = s.points[i].y(), cloud[i].z = s.points[i].z();
    cloud.width = static_cast<std::uint32_t>(s.image.columns);
    cloud.height = static_cast<std::uint32_t>(s.image.rows);
    cloud.is_dense = false;
    return cloud;
  }();
  return c;
}

std::string file(const std::string& name) { return "/tmp/voxnav_bench_scan_io_" + std::to_string(::getpid()) + "_" + name; }

std::size_t sizeOf(const std::string& path) { return static_cast<std::size_t>(std::filesystem::file_size(path)); }

void finish(benchmark::State& state, const std::string& path) {
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * sizeOf(path)));
  state.counters["file_MB"] = static_cast<double>(sizeOf(path)) / 1e6;
}

const PcdEncoding kPcd[3] = {PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed};
const PlyEncoding kPly[3] = {PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian};

void oursPcdWrite(benchmark::State& state) {
  CloudWriteOptions o;
  o.pcd = kPcd[state.range(0)];
  const std::string path = file(std::string("ours_") + pcdEncodingName(o.pcd) + ".pcd");
  for (auto _ : state) writeOrganisedCloud(path, scan(), o);
  finish(state, path);
}

void oursPcdRead(benchmark::State& state) {
  CloudWriteOptions o;
  o.pcd = kPcd[state.range(0)];
  const std::string path = file(std::string("ours_") + pcdEncodingName(o.pcd) + ".pcd");
  writeOrganisedCloud(path, scan(), o);
  for (auto _ : state) benchmark::DoNotOptimize(readOrganisedCloud(path));
  finish(state, path);
}

int pclSave(const std::string& path, int encoding) {
  const auto& c = pclCloud();
  return encoding == 0 ? pcl::io::savePCDFileASCII(path, c) : encoding == 1 ? pcl::io::savePCDFileBinary(path, c)
                                                                            : pcl::io::savePCDFileBinaryCompressed(path, c);
}

void pclPcdWrite(benchmark::State& state) {
  const std::string path = file(std::string("pcl_") + pcdEncodingName(kPcd[state.range(0)]) + ".pcd");
  for (auto _ : state) {
    if (pclSave(path, static_cast<int>(state.range(0))) != 0) state.SkipWithError("PCL could not write");
  }
  finish(state, path);
}

void pclPcdRead(benchmark::State& state) {
  const std::string path = file(std::string("pcl_") + pcdEncodingName(kPcd[state.range(0)]) + ".pcd");
  pclSave(path, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    pcl::PointCloud<pcl::PointXYZ> c;
    if (pcl::io::loadPCDFile(path, c) != 0) state.SkipWithError("PCL could not read");
    benchmark::DoNotOptimize(c.data());
  }
  finish(state, path);
}

void oursPlyWrite(benchmark::State& state) {
  CloudWriteOptions o;
  o.ply = kPly[state.range(0)];
  const std::string path = file(std::string("ours_") + plyEncodingName(o.ply) + ".ply");
  for (auto _ : state) writeOrganisedCloud(path, scan(), o);
  finish(state, path);
}

void oursPlyRead(benchmark::State& state) {
  CloudWriteOptions o;
  o.ply = kPly[state.range(0)];
  const std::string path = file(std::string("ours_") + plyEncodingName(o.ply) + ".ply");
  writeOrganisedCloud(path, scan(), o);
  for (auto _ : state) benchmark::DoNotOptimize(readOrganisedCloud(path));
  finish(state, path);
}

/// PCL's PLY writer on the returns (as ours writes them), ascii or binary little-endian.
const pcl::PointCloud<pcl::PointXYZ>& pclReturns() {
  static const pcl::PointCloud<pcl::PointXYZ> c = [] {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    for (const auto& p : scan().points) {
      if (p.allFinite()) cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    }
    return cloud;
  }();
  return c;
}

void pclPlyWrite(benchmark::State& state) {
  const bool binary = state.range(0) == 1;
  const std::string path = file(std::string("pcl_") + (binary ? "binary" : "ascii") + ".ply");
  for (auto _ : state) {
    if (pcl::PLYWriter().write(path, pclReturns(), binary, /*use_camera=*/false) != 0) state.SkipWithError("PCL could not write");
  }
  finish(state, path);
}

void pclPlyRead(benchmark::State& state) {
  const bool binary = state.range(0) == 1;
  const std::string path = file(std::string("pcl_") + (binary ? "binary" : "ascii") + ".ply");
  pcl::PLYWriter().write(path, pclReturns(), binary, false);
  for (auto _ : state) {
    pcl::PointCloud<pcl::PointXYZ> c;
    if (pcl::io::loadPLYFile(path, c) != 0) state.SkipWithError("PCL could not read");
    benchmark::DoNotOptimize(c.data());
  }
  finish(state, path);
}

void e57Write(benchmark::State& state) {
  const std::vector<ScanCloud> scans = {scanCloudFrom(scan())};
  const std::string path = file("ours.e57");
  for (auto _ : state) writeE57(path, scans);
  finish(state, path);
}

void e57Read(benchmark::State& state) {
  const std::string path = file("ours.e57");
  writeE57(path, {scanCloudFrom(scan())});
  for (auto _ : state) benchmark::DoNotOptimize(readE57(path));
  finish(state, path);
}

void ptxWrite(benchmark::State& state) {
  const std::string path = file("ours.ptx");
  for (auto _ : state) writePtx(path, {scan()});
  finish(state, path);
}

void ptxRead(benchmark::State& state) {
  const std::string path = file("ours.ptx");
  writePtx(path, {scan()});
  for (auto _ : state) benchmark::DoNotOptimize(readPtx(path));
  finish(state, path);
}

/// Collects bytes per second by name for the ratio table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> rate;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const auto it = r.counters.find("bytes_per_second");
      if (it != r.counters.end()) rate[r.benchmark_name()] = it->second;
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

// Arguments: the encoding's index in kPcd / kPly (PCL's PLY writer: 0 ascii, 1 binary).
BENCHMARK(oursPcdWrite)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(pclPcdWrite)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(oursPcdRead)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(pclPcdRead)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(oursPlyWrite)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(pclPlyWrite)->DenseRange(0, 1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(oursPlyRead)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(pclPlyRead)->DenseRange(0, 1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(e57Write)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(e57Read)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(ptxWrite)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(ptxRead)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  (void)scan();
  (void)pclCloud();
  (void)pclReturns();
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  // ours / PCL, MB/s (10^6 bytes), on the same format and direction.
  std::printf("\n%-30s %10s %10s %8s\n", "format, direction", "ours MB/s", "PCL MB/s", "ratio");
  auto row = [&](const std::string& label, const std::string& ours, const std::string& theirs) {
    const auto a = reporter.rate.find(ours), b = reporter.rate.find(theirs);
    if (a == reporter.rate.end()) return;
    const double o = a->second / 1e6, p = b == reporter.rate.end() ? 0.0 : b->second / 1e6;
    if (p > 0) std::printf("%-30s %10.0f %10.0f %8.1f\n", label.c_str(), o, p, o / p);
    else std::printf("%-30s %10.0f %10s %8s\n", label.c_str(), o, "-", "-");
  };
  for (int e = 0; e < 3; ++e) {
    const std::string s = "/" + std::to_string(e) + "/iterations:";
    row(std::string("PCD ") + pcdEncodingName(kPcd[e]) + " write", "oursPcdWrite" + s + "3/real_time", "pclPcdWrite" + s + "1/real_time");
    row(std::string("PCD ") + pcdEncodingName(kPcd[e]) + " read", "oursPcdRead" + s + "3/real_time", "pclPcdRead" + s + "1/real_time");
  }
  for (int e = 0; e < 3; ++e) {
    const std::string s = "/" + std::to_string(e) + "/iterations:";
    const std::string pcl = e < 2 ? "/" + std::to_string(e) + "/iterations:1/real_time" : "none";
    row(std::string("PLY ") + plyEncodingName(kPly[e]) + " write", "oursPlyWrite" + s + "3/real_time", "pclPlyWrite" + pcl);
    row(std::string("PLY ") + plyEncodingName(kPly[e]) + " read", "oursPlyRead" + s + "3/real_time", "pclPlyRead" + pcl);
  }
  row("E57 float write", "e57Write/iterations:2/real_time", "none");
  row("E57 float read", "e57Read/iterations:2/real_time", "none");
  row("PTX write", "ptxWrite/iterations:1/real_time", "none");
  row("PTX read", "ptxRead/iterations:1/real_time", "none");
  for (const auto& entry : std::filesystem::directory_iterator("/tmp")) {
    if (entry.path().filename().string().rfind("voxnav_bench_scan_io_" + std::to_string(::getpid()), 0) == 0) {
      std::filesystem::remove(entry.path());
    }
  }
  return 0;
}
