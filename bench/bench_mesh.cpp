/// \file bench_mesh.cpp
/// \brief Models from BIM meshes (issue 13): MeshVoxelizer on the duplex, and voxelize +
///        NavigableSpace against Recast's rasterize + filters + erode from the same triangles.
///
/// Input: `../shared/data/ifc/duplex.ifc` (or `--ifc FILE`), read by io::readIfc with the
/// default BimElementFilter (doors and windows left out: doorways open). Both pipelines get the
/// same triangles; Recast's parameters are the pedestrian converted as Recast's samples convert
/// an agent (walkableHeight = ceil(h / ch), walkableClimb = floor(climb / ch), walkableRadius =
/// ceil(r / cs)), with cs = ch = the voxel size.
///
/// Benchmarks (Google Benchmark; wall time, medians with --benchmark_repetitions):
///   BM_ReadIfc                   parse + mesh of the file
///   BM_Voxelize/<mm>/<threads>   MeshVoxelizer; counter overlaps_per_s_per_thread
///   BM_Ours/<mm>/<threads>       voxelize + NavigableSpace (what `voxnav build mesh` + `navigate` need)
///   BM_Recast/<mm>               RecastWalkable from the triangles (copy, mark, rasterize, filters, erode)
/// The report (first; --report-only / --no-report) prints, per storey, our navigable floor and
/// Recast's walkable area, both pipelines' median times over the same repetitions in one run
/// and their ratio, and the peak memory of the 2.5 cm model in a forked child; `--pictures DIR`
/// also writes a plan per level of where the two disagree.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <voxnav/builders/bim_elements.h>
#include <voxnav/builders/mesh_voxelizer.h>
#include <voxnav/core/memory.h>
#include <voxnav/core/image.h>
#include <voxnav/io/ifc_import.h>
#include <voxnav/io/image_file.h>
#include <voxnav/navigation/navigable_space.h>

#include "bench_memory.h"
#include "recast_walkable.h"

namespace {

using voxnav::GridGeometry;
using voxnav::TriangleMesh;
using voxnav::VoxelModel;

std::string g_ifc = std::string(VOXNAV_SOURCE_DIR) + "/../shared/data/ifc/duplex.ifc";
std::string g_pictures;  ///< --pictures DIR: the report's difference plans

struct Building {
  voxnav::io::IfcModel ifc;
  TriangleMesh mesh;                 ///< the solid elements' triangles
  std::vector<std::uint32_t> parts;  ///< the element of each triangle (MeshVoxelizer's closed parts)
};

/// The default element filter as the reader's predicate.
voxnav::io::IfcReadOptions solidElements() {
  voxnav::io::IfcReadOptions options;
  const voxnav::BimElementFilter filter;
  options.mesh = [filter](const std::string& base, const std::string& own) { return filter.solid(base, own); };
  return options;
}

const Building& building() {
  static const std::unique_ptr<Building> b = [] {
    if (!std::filesystem::exists(g_ifc)) {
      std::fprintf(stderr, "bench_mesh: %s is not here (pass --ifc FILE)\n", g_ifc.c_str());
      std::exit(1);
    }
    auto out = std::make_unique<Building>();
    out->ifc = voxnav::io::readIfc(g_ifc, solidElements());
    out->mesh = voxnav::io::mergedMesh(out->ifc, &out->parts);
    return out;
  }();
  return *b;
}

VoxelModel voxelize(double voxelSize, int threads, voxnav::MeshVoxelizerStats* stats = nullptr) {
  voxnav::MeshVoxelizer v;
  v.setInputMesh(building().mesh);
  v.setVoxelSize(voxelSize);
  v.setThreads(threads);
  v.setTriangleParts(building().parts);
  VoxelModel model;
  v.compute(model);
  if (stats != nullptr) *stats = v.stats();
  return model;
}

/// Our navigable space; `everything`: every layer component (Recast keeps every walkable span),
/// else the largest (NavigableSpace's default).
voxnav::NavigableSpaceResult navigable(const VoxelModel& model, bool everything = false) {
  voxnav::NavigableSpace nav;
  nav.setInputGrid(model);
  if (everything) nav.keepAllAbove(0.0);
  voxnav::NavigableSpaceResult r;
  nav.compute(r);
  return r;
}

/// The pedestrian as Recast's samples convert an agent (file header).
voxnav::bench::RecastWalkableParams recastParams(double cs) {
  const voxnav::Actor a = voxnav::Actor::pedestrian();
  voxnav::bench::RecastWalkableParams p;
  p.cellSize = p.cellHeight = static_cast<float>(cs);
  p.walkableSlopeAngle = 45.0f;
  p.walkableHeight = static_cast<int>(std::ceil(a.height / cs - 1e-9));
  p.walkableClimb = static_cast<int>(std::floor(a.maxStep / cs + 1e-9));
  p.walkableRadius = static_cast<int>(std::ceil(a.clearance / cs - 1e-9));
  return p;
}

voxnav::bench::RecastWalkableResult recast(double cs, bool collect) {
  const GridGeometry bounds = voxnav::meshGridGeometry(building().mesh, cs);
  voxnav::bench::RecastWalkable rw;
  rw.setInputMesh(building().mesh, bounds);
  rw.setParameters(recastParams(cs));
  rw.setCollectSpans(collect);
  voxnav::bench::RecastWalkableResult r;
  rw.compute(r);
  return r;
}

double secondsOf(const std::function<void()>& fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// ---------------------------------------------------------------------------------------------
// Report

void memoryReport() {
  voxnav::bench::inChild("bench_mesh", [] {
    (void)building();
    voxnav::bench::resetPeakResident();
    const std::size_t before = voxnav::bench::residentBytes();
    voxnav::MeshVoxelizerStats st;
    const VoxelModel m = voxelize(0.025, 0, &st);
    const auto nav = navigable(m);
    std::printf("Duplex at 2.5 cm: %s, %zu hard voxels; navigable floor %.2f m^2; peak resident %.0f MB "
                "(%.0f MB before: the mesh and the IFC model)\n",
                m.geometry().describe().c_str(), st.surfaceVoxels + st.filledVoxels, nav.floorArea(),
                static_cast<double>(voxnav::peakResidentBytes()) / 1e6, static_cast<double>(before) / 1e6);
  });
}

void comparisonReport(double cs) {
  const Building& b = building();
  voxnav::MeshVoxelizerStats st;
  const VoxelModel model = voxelize(cs, 0, &st);
  const auto ours = navigable(model, true);
  const auto rc = recast(cs, true);
  const GridGeometry& g = model.geometry();
  const GridGeometry rb = rc.bounds;
  const double cell = cs * cs;

  // Levels: our storeys (heights holding >= 5 % of the floor, NavigableSpace::storeys()), named
  // after the nearest IFC storey; a span is on a level when its floor is within 1.5 cells.
  std::vector<double> levels;
  for (const auto& s : ours.storeys())
    if (!std::isnan(s.floorZ)) levels.push_back(s.floorZ);
  const double window = 1.5 * cs;
  auto levelOf = [&](double z) {
    for (std::size_t i = 0; i < levels.size(); ++i)
      if (std::abs(z - levels[i]) < window) return static_cast<int>(i);
    return static_cast<int>(levels.size());
  };
  const std::size_t nb = levels.size() + 1;
  std::vector<std::size_t> nOurs(nb, 0), nRecast(nb, 0), nBoth(nb, 0);
  std::vector<std::map<long, char>> oursCells(nb), recastCells(nb);
  for (const Eigen::Vector3i& v : ours.floor()) {
    const int l = levelOf(g.origin.z() + (v.z() + 1) * cs);
    ++nOurs[static_cast<std::size_t>(l)];
    oursCells[static_cast<std::size_t>(l)][static_cast<long>(v.x()) + static_cast<long>(g.dims.x()) * v.y()] = 1;
  }
  // Recast's heightfield has our grid's bounds (meshGridGeometry at the same size), so its
  // columns are our columns.
  for (const auto& sp : rc.walkable) {
    const int l = levelOf(rc.floorZ(sp.floorCell));
    ++nRecast[static_cast<std::size_t>(l)];
    const auto& cells = oursCells[static_cast<std::size_t>(l)];
    const long column = static_cast<long>(sp.x) + static_cast<long>(rb.dims.x()) * sp.y;
    nBoth[static_cast<std::size_t>(l)] += cells.count(column);
    recastCells[static_cast<std::size_t>(l)][column] = 1;
  }
  std::printf("%s at %.3g m: %zu triangles of %zu elements; ours %s; Recast walkableHeight %d, climb %d, radius %d\n",
              std::filesystem::path(g_ifc).filename().c_str(), cs, b.mesh.triangles.size(), b.ifc.elements.size(),
              g.describe().c_str(), recastParams(cs).walkableHeight, recastParams(cs).walkableClimb,
              recastParams(cs).walkableRadius);
  std::printf("  %-34s %10s %10s %10s %10s %10s %8s\n", "level", "ours m^2", "Recast m^2", "both m^2", "ours only",
              "Recast only", "diff");
  for (std::size_t l = 0; l < nb; ++l) {
    char label[96];
    if (l < levels.size()) {
      std::string name = "?";
      double best = 1e9;
      for (const auto& s : b.ifc.storeys)
        if (std::abs(s.elevation - levels[l]) < best) {
          best = std::abs(s.elevation - levels[l]);
          name = s.name;
        }
      std::snprintf(label, sizeof label, "z %.2f m (near storey '%s')", levels[l], name.c_str());
    } else {
      std::snprintf(label, sizeof label, "other heights (stairs, roof ...)");
    }
    const double o = static_cast<double>(nOurs[l]) * cell, r = static_cast<double>(nRecast[l]) * cell,
                 both = static_cast<double>(nBoth[l]) * cell;
    std::printf("  %-34s %10.2f %10.2f %10.2f %10.2f %10.2f %7.1f%%\n", label, o, r, both, o - both, r - both,
                r > 0 ? 100.0 * (o - r) / r : 0.0);
  }
  std::printf("  %-34s %10.2f %10.2f\n", "total", ours.floorArea(), rc.area());
  std::printf("  ours: every one of %zu layer components kept, as Recast keeps every walkable span\n",
              ours.components.size());
  // Plans of the differences, one picture per level (grey both, blue ours only, red Recast only,
  // the model's hard columns light): where people would rather look than read.
  if (!g_pictures.empty()) {
    std::filesystem::create_directories(g_pictures);
    const int scale = 4;
    for (std::size_t l = 0; l < nb; ++l) {
      voxnav::Image img(g.dims.x() * scale, g.dims.y() * scale, voxnav::Rgb{255, 255, 255});
      for (int y = 0; y < g.dims.y(); ++y)
        for (int x = 0; x < g.dims.x(); ++x) {
          const long c = static_cast<long>(x) + static_cast<long>(g.dims.x()) * y;
          const bool o = oursCells[l].count(c) != 0, r = recastCells[l].count(c) != 0;
          voxnav::Rgb colour{235, 235, 235};
          if (o && r) colour = {150, 150, 150};
          else if (o) colour = {40, 90, 220};
          else if (r) colour = {220, 40, 40};
          else {
            bool hard = false;
            for (int z = 0; z < g.dims.z() && !hard; ++z) hard = model.at(x, y, z) == voxnav::kHard;
            if (!hard) colour = {255, 255, 255};
          }
          for (int dy = 0; dy < scale; ++dy)
            for (int dx = 0; dx < scale; ++dx)
              img.pixels[static_cast<std::size_t>(x * scale + dx) +
                         static_cast<std::size_t>(img.width) * static_cast<std::size_t>((g.dims.y() - 1 - y) * scale + dy)] = colour;
        }
      const std::string file = g_pictures + "/recast_vs_ours_level" + std::to_string(l) + ".png";
      voxnav::io::writePng(file, img);
      std::printf("  picture: %s (grey both, blue ours only, red Recast only)\n", file.c_str());
    }
  }

  // Times: the same number of runs of each, interleaved, medians.
  const int runs = 5;
  std::vector<double> tOurs1, tOursAll, tRecast;
  for (int i = 0; i < runs; ++i) {
    tOurs1.push_back(secondsOf([&] { (void)navigable(voxelize(cs, 1)); }));
    tOursAll.push_back(secondsOf([&] { (void)navigable(voxelize(cs, 0)); }));
    tRecast.push_back(secondsOf([&] { (void)recast(cs, false); }));
  }
  const double o1 = median(tOurs1), oa = median(tOursAll), r = median(tRecast);
  std::printf("  time (median of %d): ours 1 thread %.3f s, ours all threads %.3f s, Recast (1 thread) %.3f s; "
              "Recast / ours = %.2f (1 thread), %.2f (all)\n",
              runs, o1, oa, r, r / o1, r / oa);
  std::printf("  voxelization: %zu overlap tests, %zu overlaps, %.1f M overlaps/s on %s threads\n", st.overlapTests,
              st.overlaps, static_cast<double>(st.overlaps) / st.secondsSurface / 1e6, "all");
}

// ---------------------------------------------------------------------------------------------
// Benchmarks

void BM_ReadIfc(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(voxnav::io::readIfc(g_ifc, solidElements()));
}
BENCHMARK(BM_ReadIfc)->Unit(benchmark::kMillisecond);

void BM_Voxelize(benchmark::State& state) {
  const double cs = static_cast<double>(state.range(0)) / 1000.0;
  const int threads = static_cast<int>(state.range(1));
  (void)building();
  voxnav::MeshVoxelizerStats st;
  double surfaceSeconds = 0.0, fillSeconds = 0.0;
  std::size_t overlaps = 0, runs = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(voxelize(cs, threads, &st));
    surfaceSeconds += st.secondsSurface;
    fillSeconds += st.secondsFill;
    overlaps += st.overlaps;
    ++runs;
  }
  state.counters["surface_ms"] = 1e3 * surfaceSeconds / static_cast<double>(runs);
  state.counters["fill_ms"] = 1e3 * fillSeconds / static_cast<double>(runs);
  const int used = threads == 0 ? static_cast<int>(std::thread::hardware_concurrency()) : threads;
  state.counters["overlaps"] = static_cast<double>(st.overlaps);
  state.counters["overlaps_per_s_per_thread"] =
      static_cast<double>(overlaps) / surfaceSeconds / static_cast<double>(std::max(1, used));
}
BENCHMARK(BM_Voxelize)->Args({50, 1})->Args({50, 0})->Args({25, 1})->Args({25, 0})->Unit(benchmark::kMillisecond);

void BM_Ours(benchmark::State& state) {
  const double cs = static_cast<double>(state.range(0)) / 1000.0;
  const int threads = static_cast<int>(state.range(1));
  (void)building();
  for (auto _ : state) benchmark::DoNotOptimize(navigable(voxelize(cs, threads)));
}
BENCHMARK(BM_Ours)->Args({50, 1})->Args({50, 0})->Unit(benchmark::kMillisecond);

void BM_Recast(benchmark::State& state) {
  const double cs = static_cast<double>(state.range(0)) / 1000.0;
  (void)building();
  for (auto _ : state) benchmark::DoNotOptimize(recast(cs, false));
}
BENCHMARK(BM_Recast)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  const voxnav::bench::ReportFlags flags = voxnav::bench::parseReportFlags(argc, argv);
  std::vector<char*> args;
  for (std::size_t i = 0; i < flags.rest.size(); ++i) {
    if (std::strcmp(flags.rest[i], "--ifc") == 0 && i + 1 < flags.rest.size()) {
      g_ifc = flags.rest[++i];
    } else if (std::strcmp(flags.rest[i], "--pictures") == 0 && i + 1 < flags.rest.size()) {
      g_pictures = flags.rest[++i];
    } else {
      args.push_back(flags.rest[i]);
    }
  }
  if (flags.report) {
    memoryReport();  // first: the child is forked before anything is cached here
    comparisonReport(0.05);
    std::printf("\n");
    std::fflush(stdout);
  }
  if (!flags.benchmarks) return 0;
  return voxnav::bench::runBenchmarks(args);
}
