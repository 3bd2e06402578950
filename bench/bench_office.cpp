/// \file bench_office.cpp
/// \brief The office navigation (the paper's floor plan case) step by step, on the committed
///        datasets/office/ plans: 519 x 674 x 196 voxels of 4.572 cm (68.6 M voxels).
///
/// Steps, each for the paper's variant (NavigableSpace::Mode::AirLayer, a 5-voxel layer, no
/// headroom test) and the pedestrian (the full actor test):
///  - building the model from the plans (FloorplanBuilder: seven 1557 x 2022 PNGs);
///  - findFloorCandidates;
///  - NavigableSpace::compute (candidates, layer, components, the largest kept);
///  - DistanceField::compute from the main entrance, and from the main entrance and the emergency
///    exit (nearest-exit labels included);
///  - 20 routes from random navigable floor voxels (seed 1) through the two-exit field.
///
/// Before the benchmarks the program prints peak memory (skip with --no-report, or run only it
/// with --report-only): every step runs in a forked child that builds its inputs, resets the peak
/// RSS (echo 5 > /proc/self/clear_refs) and reads VmHWM after the step, as bench_navigation does.
/// Benchmarks report wall and CPU time (single-threaded code).

#include <benchmark/benchmark.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <voxnav/builders/floorplan.h>
#include <voxnav/core/memory.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/text_file.h>
#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/navigation/routes.h>

#include "office_plans.h"

#include "bench_memory.h"

namespace {

using voxnav::bench::residentBytes;
using voxnav::bench::resetPeakResident;
void inChild(const std::function<void()>& fn) { voxnav::bench::inChild("bench_office", fn); }

using voxnav::VoxelModel;
using ModelPtr = std::shared_ptr<const VoxelModel>;
using SpacePtr = std::shared_ptr<voxnav::NavigableSpaceResult>;
using FieldPtr = std::shared_ptr<voxnav::DistanceFieldResult>;

const std::string kConfig = std::string(VOXNAV_SOURCE_DIR) + "/datasets/office/office.json";

enum class Variant { Paper, Pedestrian };
const char* nameOf(Variant v) { return v == Variant::Paper ? "paper" : "pedestrian"; }

VoxelModel buildOffice(voxnav::FloorplanBuildReport* report = nullptr) {
  voxnav::FloorplanBuilder b;
  b.setInputFile(kConfig, voxnav::io::tryReadTextFile);
  b.setImageReader(voxnav::io::readGreyImage);
  VoxelModel m;
  b.compute(m);
  if (report) *report = b.report();
  return m;
}

voxnav::Actor actorOf(Variant v, double voxelSize) {
  if (v == Variant::Pedestrian) return voxnav::Actor::pedestrian();
  voxnav::Actor a;  // the paper's office set-up: only the 5-voxel layer is used in AirLayer mode
  a.name = "air layer";
  a.layerThickness = 5 * voxelSize;
  a.maxStep = 2.5 * voxelSize;
  return a;
}
voxnav::NavigableSpace::Mode modeOf(Variant v) {
  return v == Variant::Paper ? voxnav::NavigableSpace::Mode::AirLayer : voxnav::NavigableSpace::Mode::Actor;
}

std::vector<voxnav::ExitPoint> exits(int count) {
  const auto& f = voxnav::office::officeFacts();
  std::vector<voxnav::ExitPoint> out;
  for (const voxnav::office::Exit* e : {&f.mainEntrance, &f.emergencyExit}) {
    if (static_cast<int>(out.size()) < count) out.push_back({{e->point[0], e->point[1], e->point[2]}, e->name});
  }
  return out;
}

std::vector<Eigen::Vector3i> candidates(const VoxelModel& m, Variant v) {
  return voxnav::findFloorCandidates(m, voxnav::ClassScheme::Model, voxnav::ActorKernel::of(actorOf(v, m.geometry().voxelSize), m.geometry().voxelSize),
                                     modeOf(v));
}

SpacePtr navigable(const ModelPtr& m, Variant v) {
  voxnav::NavigableSpace nav;
  nav.setInputGrid(m);
  nav.setActor(actorOf(v, m->geometry().voxelSize));
  nav.setMode(modeOf(v));
  auto r = std::make_shared<voxnav::NavigableSpaceResult>();
  nav.compute(*r);
  return r;
}

FieldPtr field(const SpacePtr& space, int exitCount) {
  voxnav::DistanceField df;
  df.setInputSpace(space);
  for (const auto& e : exits(exitCount)) df.addExit(e.position, e.name);
  auto r = std::make_shared<voxnav::DistanceFieldResult>();
  df.compute(*r);
  return r;
}

std::vector<voxnav::Route> routes(const FieldPtr& f) {
  voxnav::RoutePlanner rp;
  rp.setInputField(f);
  return rp.routes(rp.randomSources(20, 1));
}

// ---------------------------------------------------------------------------------------------
// Memory (the method of bench_navigation.cpp)




/// What a step needs, built before the peak is reset.
struct Inputs {
  ModelPtr model;
  SpacePtr space;
  FieldPtr field;
};

/// One line of the memory table: `prepare` builds the inputs, then the peak during `step`.
void measurePeak(const std::string& name, const std::function<void(Inputs&)>& prepare,
                 const std::function<std::string(Inputs&)>& step) {
  inChild([&] {
    Inputs in;
    prepare(in);
    const double voxels = in.model ? static_cast<double>(in.model->geometry().voxelCount()) : 519.0 * 674 * 196;
    const std::size_t before = residentBytes();
    const bool reset = resetPeakResident();
    const auto start = std::chrono::steady_clock::now();
    const std::string note = step(in);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t peak = voxnav::peakResidentBytes();
    std::printf("  %-50s before %7.1f MB  peak %7.1f MB = %5.2f B/voxel (+%5.2f)%s  %.3f s  %s\n", name.c_str(),
                static_cast<double>(before) / 1048576.0, static_cast<double>(peak) / 1048576.0,
                static_cast<double>(peak) / voxels, (static_cast<double>(peak) - static_cast<double>(before)) / voxels,
                reset ? "" : " [peak not reset]", seconds, note.c_str());
  });
}

void memoryReport() {
  std::printf("Peak memory, office (each line a forked child; B/voxel = peak RSS / 68.6 M grid voxels; + = growth "
              "during the step)\n");
  const auto none = [](Inputs&) {};
  const auto model = [](Inputs& in) { in.model = std::make_shared<const VoxelModel>(buildOffice()); };
  measurePeak("build from the plans", none, [](Inputs& in) {
    voxnav::FloorplanBuildReport r;
    in.model = std::make_shared<const VoxelModel>(buildOffice(&r));
    char buf[160];
    std::snprintf(buf, sizeof buf, "%zu hard voxels (read %.3f s, fill %.3f s)", r.hardVoxels, r.secondsRead, r.secondsBuild);
    return std::string(buf);
  });
  for (Variant v : {Variant::Paper, Variant::Pedestrian}) {
    const std::string n = nameOf(v);
    measurePeak(n + " findFloorCandidates", model,
                [v](Inputs& in) { return std::to_string(candidates(*in.model, v).size()) + " candidates"; });
    measurePeak(n + " NavigableSpace::compute", model, [v](Inputs& in) {
      in.space = navigable(in.model, v);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%.1f m^2 floor, %zu navigable voxels, %zu components", in.space->floorArea(),
                    in.space->space.voxelCount(), in.space->components.size());
      return std::string(buf);
    });
    for (int e : {1, 2}) {
      measurePeak(n + " DistanceField, " + std::to_string(e) + (e == 1 ? " exit" : " exits"),
                  [&](Inputs& in) {
                    model(in);
                    in.space = navigable(in.model, v);
                  },
                  [e](Inputs& in) {
                    in.field = field(in.space, e);
                    char buf[160];
                    std::snprintf(buf, sizeof buf, "%zu reached, max %.2f m", in.field->reachable, in.field->maxDistance);
                    return std::string(buf);
                  });
    }
    measurePeak(n + " 20 routes", [&](Inputs& in) {
                  model(in);
                  in.space = navigable(in.model, v);
                  in.field = field(in.space, 2);
                },
                [](Inputs& in) {
                  const auto rs = routes(in.field);
                  std::size_t reached = 0;
                  for (const auto& r : rs) reached += r.reached ? 1 : 0;
                  return std::to_string(reached) + " of 20 reached";
                });
    measurePeak(n + " whole navigation (space, 2 fields, routes)", model, [v](Inputs& in) {
      in.space = navigable(in.model, v);
      const FieldPtr one = field(in.space, 1);
      in.field = field(in.space, 2);
      const auto rs = routes(in.field);
      return std::string("done");
    });
  }
}

// ---------------------------------------------------------------------------------------------
// Benchmarks (inputs built on first use and kept)

const ModelPtr& office() {
  static const ModelPtr m = std::make_shared<const VoxelModel>(buildOffice());
  return m;
}
const SpacePtr& space(Variant v) {
  static const SpacePtr paper = navigable(office(), Variant::Paper);
  static const SpacePtr pedestrian = navigable(office(), Variant::Pedestrian);
  return v == Variant::Paper ? paper : pedestrian;
}

void BM_OfficeBuild(benchmark::State& state) {
  std::size_t hard = 0;
  for (auto _ : state) {
    voxnav::FloorplanBuildReport r;
    const VoxelModel m = buildOffice(&r);
    hard = r.hardVoxels;
    benchmark::DoNotOptimize(hard);
  }
  state.counters["hard_voxels"] = static_cast<double>(hard);
}
BENCHMARK(BM_OfficeBuild)->Unit(benchmark::kMillisecond);

void BM_FloorCandidates(benchmark::State& state, Variant v) {
  const ModelPtr& m = office();
  std::size_t n = 0;
  for (auto _ : state) {
    n = candidates(*m, v).size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["candidates"] = static_cast<double>(n);
}
BENCHMARK_CAPTURE(BM_FloorCandidates, paper, Variant::Paper)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FloorCandidates, pedestrian, Variant::Pedestrian)->Unit(benchmark::kMillisecond);

void BM_NavigableSpace(benchmark::State& state, Variant v) {
  const ModelPtr& m = office();
  double area = 0;
  for (auto _ : state) {
    area = navigable(m, v)->floorArea();
    benchmark::DoNotOptimize(area);
  }
  state.counters["floor_m2"] = area;
}
BENCHMARK_CAPTURE(BM_NavigableSpace, paper, Variant::Paper)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_NavigableSpace, pedestrian, Variant::Pedestrian)->Unit(benchmark::kMillisecond);

void BM_DistanceField(benchmark::State& state, Variant v, int exitCount) {
  const SpacePtr& s = space(v);
  float maxDistance = 0;
  for (auto _ : state) {
    maxDistance = field(s, exitCount)->maxDistance;
    benchmark::DoNotOptimize(maxDistance);
  }
  state.counters["max_m"] = maxDistance;
  state.counters["navigable_voxels"] = static_cast<double>(s->space.voxelCount());
}
BENCHMARK_CAPTURE(BM_DistanceField, paper_1_exit, Variant::Paper, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DistanceField, paper_2_exits, Variant::Paper, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DistanceField, pedestrian_1_exit, Variant::Pedestrian, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DistanceField, pedestrian_2_exits, Variant::Pedestrian, 2)->Unit(benchmark::kMillisecond);

void BM_Routes(benchmark::State& state, Variant v) {
  const FieldPtr f = field(space(v), 2);
  double length = 0;
  for (auto _ : state) {
    length = 0;
    for (const auto& r : routes(f)) length += r.smoothedLength;
    benchmark::DoNotOptimize(length);
  }
  state.counters["total_smoothed_m"] = length;
}
BENCHMARK_CAPTURE(BM_Routes, paper_20, Variant::Paper)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Routes, pedestrian_20, Variant::Pedestrian)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  voxnav::bench::ReportFlags flags = voxnav::bench::parseReportFlags(argc, argv);
  const bool report = flags.report, benchmarks = flags.benchmarks;
  std::vector<char*>& args = flags.rest;
  if (report) {
    memoryReport();  // first: the children are forked before anything is cached in this process
    std::printf("\n");
    std::fflush(stdout);
  }
  if (!benchmarks) return 0;
  return voxnav::bench::runBenchmarks(args);
}
