/// \file bench_planning.cpp
/// \brief Scanner-placement planning on the embedded apartment (datasets/apartment/apartment.boxes,
///        208 x 240 x 98 voxels of 5 cm): candidates from a target count (125, 250, 500), what each
///        sees with the demo scanner at 0.2 degrees (elevation 90 .. -60), and the selection
///        (greedy, reverse-delete, swaps). The navigable space, the targets and the voxel scene are
///        made once; each iteration is what `voxnav plan` does after them.
///
/// Run: cmake --preset bench && cmake --build build/release --target bench_planning -j2 &&
///      build/release/bench/bench_planning --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include <voxnav/builders/box_script.h>
#include <voxnav/io/text_file.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/planning/candidates.h>
#include <voxnav/planning/station_planner.h>
#include <voxnav/planning/visibility.h>
#include <voxnav/simulation/voxel_scene.h>

namespace {

using namespace voxnav;

struct Apartment {
  std::shared_ptr<const VoxelModel> model;
  NavigableSpaceResult space;
  PlanTargets targets;
  std::shared_ptr<VoxelScene> scene;
  ScannerModel scanner;

  Apartment() {
    model = std::make_shared<const VoxelModel>(rasterizeBoxes(
        evaluateBoxScriptFile(std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/apartment.boxes", io::tryReadTextFile)));
    NavigableSpace nav;
    nav.setInputGrid(*model);
    nav.compute(space);
    buildTargets(*model, space, {}, targets);
    scene = std::make_shared<VoxelScene>(model, ClassScheme::Model);
    scanner = ScannerModel::demo();
    scanner.azimuthStepDeg = 0.2;
    scanner.columns = 1800;
    scanner.elevationStepDeg = 0.2;
    scanner.rows = 751;  // 90 .. -60
  }
};

const Apartment& apartment() {
  static const Apartment a;
  return a;
}

void BM_Plan(benchmark::State& state) {
  const Apartment& a = apartment();
  std::size_t candidates = 0, rays = 0, stations = 0;
  for (auto _ : state) {
    CandidateGenerator gen;
    gen.setInputModel(*a.model);
    gen.setInputSpace(a.space);
    gen.setCount(static_cast<std::size_t>(state.range(0)));
    CandidateSet cs;
    gen.compute(cs);
    VisibilityAnalysis va;
    va.setScene(*a.scene);
    va.setInputTargets(a.targets);
    va.setInputCandidates(cs.stations);
    va.setScanner(a.scanner);
    Visibility vis;
    va.compute(vis);
    StationPlanner planner;
    planner.setInputTargets(a.targets);
    planner.setInputVisibility(vis);
    StationPlan plan;
    planner.compute(plan);
    candidates = cs.stations.size();
    rays = vis.rays;
    stations = plan.stations.size();
    benchmark::DoNotOptimize(plan.stations.data());
  }
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["rays"] = static_cast<double>(rays);
  state.counters["stations"] = static_cast<double>(stations);
}
BENCHMARK(BM_Plan)->Arg(125)->Arg(250)->Arg(500)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
