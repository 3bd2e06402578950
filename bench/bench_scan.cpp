/// \file bench_scan.cpp
/// \brief Simulated laser scans of the apartment: rays per second through MeshScene (Embree on
///        the voxel surface mesh), VoxelScene (exact voxel traversal) and a bare Embree loop
///        (the baseline, no voxnav code in it); and the time of one full-dome station.
///
/// Rays: every beam of a scanner at a station, world directions in range-image order (the
/// order ScanSimulator casts them in), segment [minRange, maxRange]. Scanners: `demo`
/// (0.5 x 0.5 degrees, 720 x 301) and `fine` (0.2 x 0.2 degrees over the same span, 1800 x 751).
/// Stations (datasets/apartment/stations.csv): `upper_hall` (6.0, 5.2, 4.0) and `ground_hall`
/// (6.5, 5.2, 1.6). Everything on 2 threads, wall time (UseRealTime), rays/s as items/s.
///
/// The bare loops build their own device and scene from the same mesh with the same settings
/// as MeshScene (RTC_SCENE_FLAG_ROBUST, RTC_BUILD_QUALITY_HIGH), and split the rays into chunks
/// of 1024 that 2 std::threads take from an atomic counter: `BM_BareEmbree1` calls rtcIntersect1
/// per ray (the baseline), `BM_BareEmbree4/8/16` rtcIntersect4/8/16 per 4/8/16 consecutive rays
/// (coherent flag; 16 is the path MeshScene takes), `BM_BareEmbree16NotRobust` the same on a scene
/// without RTC_SCENE_FLAG_ROBUST. `--no-report` skips the report printed first (scene sizes, build
/// times, agreement of the two scenes on the benchmark rays).

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <voxnav/builders/box_script.h>
#include <voxnav/core/voxel_surface.h>
#include <voxnav/io/text_file.h>
#include <voxnav/simulation/mesh_scene.h>
#include <voxnav/simulation/scan_simulator.h>
#include <voxnav/simulation/voxel_scene.h>

namespace {

using voxnav::MeshScene;
using voxnav::RayBatch;
using voxnav::RayHits;
using voxnav::ScannerModel;
using voxnav::VoxelScene;

constexpr int kThreads = 2;

std::shared_ptr<const voxnav::VoxelModel> apartment() {
  static const std::shared_ptr<const voxnav::VoxelModel> m = std::make_shared<voxnav::VoxelModel>(voxnav::rasterizeBoxes(
      voxnav::evaluateBoxScriptFile(std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/apartment.boxes", voxnav::io::tryReadTextFile)));
  return m;
}
const voxnav::TriangleMesh& apartmentMesh() {
  static const voxnav::TriangleMesh mesh = voxnav::voxelSurfaceMesh(*apartment(), voxnav::kHard);
  return mesh;
}
const MeshScene& meshScene() {
  static const MeshScene s(apartmentMesh());
  return s;
}
const VoxelScene& voxelScene() {
  static const VoxelScene s(apartment(), voxnav::ClassScheme::Model);
  return s;
}

ScannerModel scanner(int which) {
  ScannerModel s = ScannerModel::demo();
  if (which == 1) {
    s.name = "fine";
    s.azimuthStepDeg = 0.2;
    s.elevationStepDeg = 0.2;
    s.columns = 1800;
    s.rows = 751;  // 90 .. -60
  }
  return s;
}
const char* const kScannerNames[] = {"demo", "fine"};
const Eigen::Vector3f kStations[] = {{6.0f, 5.2f, 4.0f}, {6.5f, 5.2f, 1.6f}};
const char* const kStationNames[] = {"upper_hall", "ground_hall"};

struct Rays {
  Eigen::Vector3f origin;
  std::vector<Eigen::Vector3f> dirs;
  float tNear = 0, tFar = 0;
  [[nodiscard]] RayBatch batch() const {
    RayBatch b;
    b.origin = origin;
    b.directions = dirs.data();
    b.count = dirs.size();
    b.tNear = tNear;
    b.tFar = tFar;
    return b;
  }
};
const Rays& rays(int scannerIndex, int station) {
  static Rays cache[2][2];
  Rays& r = cache[scannerIndex][station];
  if (r.dirs.empty()) {
    const ScannerModel s = scanner(scannerIndex);
    r.origin = kStations[station];
    r.tNear = static_cast<float>(s.minRange);
    r.tFar = static_cast<float>(s.maxRange);
    r.dirs.reserve(s.beams());
    for (int row = 0; row < s.rows; ++row)
      for (int c = 0; c < s.columns; ++c) r.dirs.push_back(s.direction(row, c).cast<float>());
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// The bare Embree baseline: its own device and scene, plain loops.
// ---------------------------------------------------------------------------------------------
struct BareEmbree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  BareEmbree(const voxnav::TriangleMesh& mesh, bool robust) {
    device = rtcNewDevice("verbose=0");
    if (!device) throw std::runtime_error("rtcNewDevice failed");
    scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(scene, robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_HIGH);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, mesh.vertices.size()));
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, mesh.triangles.size()));
    std::memcpy(v, mesh.vertices.data(), mesh.vertices.size() * 12);
    std::memcpy(t, mesh.triangles.data(), mesh.triangles.size() * 12);
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene);
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) throw std::runtime_error("Embree error");
  }
  ~BareEmbree() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  BareEmbree(const BareEmbree&) = delete;
  BareEmbree& operator=(const BareEmbree&) = delete;
};
const BareEmbree& bare() {
  static const BareEmbree b(apartmentMesh(), true);
  return b;
}
const BareEmbree& bareNotRobust() {
  static const BareEmbree b(apartmentMesh(), false);
  return b;
}

/// Two std::threads take chunks of 1024 rays from an atomic counter and run `body` on them.
template <class Body>
void twoThreads(std::size_t count, Body body) {
  std::atomic<std::size_t> next{0};
  auto work = [&]() {
    for (;;) {
      const std::size_t b = next.fetch_add(1024);
      if (b >= count) return;
      body(b, std::min(count, b + 1024));
    }
  };
  std::thread other(work);
  work();
  other.join();
}

void bare1(const Rays& r, std::vector<float>& out) {
  RTCScene scene = bare().scene;
  twoThreads(r.dirs.size(), [&](std::size_t b, std::size_t e) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (std::size_t i = b; i < e; ++i) {
      RTCRayHit rh;
      rh.ray.org_x = r.origin.x();
      rh.ray.org_y = r.origin.y();
      rh.ray.org_z = r.origin.z();
      rh.ray.dir_x = r.dirs[i].x();
      rh.ray.dir_y = r.dirs[i].y();
      rh.ray.dir_z = r.dirs[i].z();
      rh.ray.tnear = r.tNear;
      rh.ray.tfar = r.tFar;
      rh.ray.time = 0;
      rh.ray.mask = ~0u;
      rh.ray.id = 0;
      rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &ctx, &rh);
      out[i] = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar : INFINITY;
    }
  });
}

template <int N, class RayHitN, class Fn>
void bareN(const Rays& r, std::vector<float>& out, Fn intersectN, RTCScene scene = bare().scene) {
  twoThreads(r.dirs.size(), [&](std::size_t b, std::size_t e) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RayHitN rh;
    alignas(64) int valid[N];
    for (std::size_t p = b; p < e; p += N) {
      for (int k = 0; k < N; ++k) {
        const std::size_t i = std::min(p + static_cast<std::size_t>(k), e - 1);
        valid[k] = p + static_cast<std::size_t>(k) < e ? -1 : 0;
        rh.ray.org_x[k] = r.origin.x();
        rh.ray.org_y[k] = r.origin.y();
        rh.ray.org_z[k] = r.origin.z();
        rh.ray.dir_x[k] = r.dirs[i].x();
        rh.ray.dir_y[k] = r.dirs[i].y();
        rh.ray.dir_z[k] = r.dirs[i].z();
        rh.ray.tnear[k] = r.tNear;
        rh.ray.tfar[k] = r.tFar;
        rh.ray.time[k] = 0;
        rh.ray.mask[k] = ~0u;
        rh.ray.id[k] = 0;
        rh.ray.flags[k] = 0;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      intersectN(valid, scene, &ctx, &rh);
      for (int k = 0; k < N && p + static_cast<std::size_t>(k) < e; ++k) {
        out[p + static_cast<std::size_t>(k)] = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar[k] : INFINITY;
      }
    }
  });
}

void setRays(benchmark::State& state, const Rays& r) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(r.dirs.size()));
  state.counters["rays"] = static_cast<double>(r.dirs.size());
}

void BM_BareEmbree1(benchmark::State& state) {
  const Rays& r = rays(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::vector<float> out(r.dirs.size());
  for (auto _ : state) {
    bare1(r, out);
    benchmark::DoNotOptimize(out.data());
  }
  setRays(state, r);
}

void BM_BareEmbree4(benchmark::State& state) {
  const Rays& r = rays(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::vector<float> out(r.dirs.size());
  for (auto _ : state) {
    bareN<4, RTCRayHit4>(r, out, [](const int* v, RTCScene s, RTCIntersectContext* c, RTCRayHit4* h) { rtcIntersect4(v, s, c, h); });
    benchmark::DoNotOptimize(out.data());
  }
  setRays(state, r);
}

void BM_BareEmbree8(benchmark::State& state) {
  const Rays& r = rays(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::vector<float> out(r.dirs.size());
  for (auto _ : state) {
    bareN<8, RTCRayHit8>(r, out, [](const int* v, RTCScene s, RTCIntersectContext* c, RTCRayHit8* h) { rtcIntersect8(v, s, c, h); });
    benchmark::DoNotOptimize(out.data());
  }
  setRays(state, r);
}

void BM_BareEmbree16(benchmark::State& state) {
  const Rays& r = rays(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::vector<float> out(r.dirs.size());
  for (auto _ : state) {
    bareN<16, RTCRayHit16>(r, out, [](const int* v, RTCScene s, RTCIntersectContext* c, RTCRayHit16* h) { rtcIntersect16(v, s, c, h); });
    benchmark::DoNotOptimize(out.data());
  }
  setRays(state, r);
}

/// The same 16-wide packets on a scene without RTC_SCENE_FLAG_ROBUST: what robustness costs.
void BM_BareEmbree16NotRobust(benchmark::State& state) {
  const Rays& r = rays(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::vector<float> out(r.dirs.size());
  RTCScene scene = bareNotRobust().scene;
  for (auto _ : state) {
    bareN<16, RTCRayHit16>(
        r, out, [](const int* v, RTCScene s, RTCIntersectContext* c, RTCRayHit16* h) { rtcIntersect16(v, s, c, h); }, scene);
    benchmark::DoNotOptimize(out.data());
  }
  setRays(state, r);
}

void BM_MeshScene(benchmark::State& state) {
  const Rays& r = rays(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const RayBatch b = r.batch();
  RayHits hits;
  for (auto _ : state) {
    meshScene().intersect(b, hits, false, kThreads);
    benchmark::DoNotOptimize(hits.distance.data());
  }
  setRays(state, r);
}

void BM_VoxelScene(benchmark::State& state) {
  const Rays& r = rays(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const RayBatch b = r.batch();
  RayHits hits;
  for (auto _ : state) {
    voxelScene().intersect(b, hits, false, kThreads);
    benchmark::DoNotOptimize(hits.distance.data());
  }
  setRays(state, r);
}

void BM_MeshSceneNormals(benchmark::State& state) {
  const Rays& r = rays(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const RayBatch b = r.batch();
  RayHits hits;
  for (auto _ : state) {
    meshScene().intersect(b, hits, true, kThreads);
    benchmark::DoNotOptimize(hits.distance.data());
  }
  setRays(state, r);
}

void BM_VoxelSceneNormals(benchmark::State& state) {
  const Rays& r = rays(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const RayBatch b = r.batch();
  RayHits hits;
  for (auto _ : state) {
    voxelScene().intersect(b, hits, true, kThreads);
    benchmark::DoNotOptimize(hits.distance.data());
  }
  setRays(state, r);
}

/// One full-dome station: ScannerModel::terrestrial() (3600 x 1800 beams, 2 mm noise) through
/// ScanSimulator, upper_hall, 2 threads. Arg 0: the mesh scene, 1: the voxel scene.
void BM_FullDomeStation(benchmark::State& state) {
  voxnav::ScanSimulator sim;
  if (state.range(0) == 0) sim.setScene(meshScene());  // borrowed: the scenes live for the whole run
  else sim.setScene(voxelScene());
  sim.setScanner(ScannerModel::terrestrial());
  sim.setThreads(kThreads);
  const voxnav::Station station{"upper_hall", voxnav::Pose::fromYawPitchRoll(kStations[0].cast<double>(), 0, 0, 0)};
  voxnav::ScanResult result;
  for (auto _ : state) {
    sim.simulate(station, result);
    benchmark::DoNotOptimize(result.points.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(result.beams));
  state.counters["hits"] = static_cast<double>(result.hits);
}

void rayArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"scanner", "station"});
  for (int s = 0; s < 2; ++s)
    for (int st = 0; st < 2; ++st) b->Args({s, st});
  b->UseRealTime()->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_BareEmbree1)->Apply(rayArgs);
BENCHMARK(BM_BareEmbree4)->Apply(rayArgs);
BENCHMARK(BM_BareEmbree8)->Apply(rayArgs);
BENCHMARK(BM_BareEmbree16)->Apply(rayArgs);
BENCHMARK(BM_BareEmbree16NotRobust)->Apply(rayArgs);
BENCHMARK(BM_MeshScene)->Apply(rayArgs);
BENCHMARK(BM_VoxelScene)->Apply(rayArgs);
BENCHMARK(BM_MeshSceneNormals)->Args({0, 0})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VoxelSceneNormals)->Args({0, 0})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullDomeStation)->ArgName("voxel")->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(2);

/// Scene sizes, build times and the agreement of the two scenes on the benchmark rays.
void report() {
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  const auto& model = *apartment();
  auto t1 = clock::now();
  const auto& mesh = apartmentMesh();
  auto t2 = clock::now();
  (void)meshScene();
  auto t3 = clock::now();
  (void)voxelScene();
  auto t4 = clock::now();
  auto ms = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  std::printf("apartment: %s, %zu hard; surface mesh %zu vertices, %zu triangles\n", model.geometry().describe().c_str(),
              model.count(voxnav::kHard), mesh.vertices.size(), mesh.triangles.size());
  std::printf("once, cold: rasterize %.0f ms, voxelSurfaceMesh %.0f ms, MeshScene build %.0f ms, VoxelScene build %.0f ms\n",
              ms(t0, t1), ms(t1, t2), ms(t2, t3), ms(t3, t4));
  // Builds again, 3 times each (median). Not benchmarks: Embree's TBB workers stay busy for a
  // moment after a build and would slow whichever benchmark ran next.
  auto median3 = [&](auto build) {
    double t[3];
    for (double& x : t) {
      const auto a = clock::now();
      build();
      x = ms(a, clock::now());
    }
    std::sort(t, t + 3);
    return t[1];
  };
  const double meshBuild = median3([] { MeshScene s(apartmentMesh()); benchmark::DoNotOptimize(&s); });
  const double voxelBuild = median3([] { VoxelScene s(apartment(), voxnav::ClassScheme::Model); benchmark::DoNotOptimize(&s); });
  std::printf("builds, median of 3: MeshScene %.0f ms, VoxelScene %.1f ms\n", meshBuild, voxelBuild);
  for (int s = 0; s < 2; ++s) {
    for (int st = 0; st < 2; ++st) {
      const Rays& r = rays(s, st);
      RayHits hm, hv;
      meshScene().intersect(r.batch(), hm, false, kThreads);
      voxelScene().intersect(r.batch(), hv, false, kThreads);
      std::vector<float> hb(r.dirs.size());
      bare1(r, hb);
      std::size_t hits = 0, hitMiss = 0, beyondVoxel = 0, bareDiffer = 0;
      double worst = 0;
      for (std::size_t i = 0; i < r.dirs.size(); ++i) {
        const bool a = std::isfinite(hm.distance[i]), b = std::isfinite(hv.distance[i]);
        bareDiffer += hb[i] != hm.distance[i] && !(std::isinf(hb[i]) && std::isinf(hm.distance[i]));
        if (a != b) {
          ++hitMiss;
          continue;
        }
        if (!a) continue;
        ++hits;
        const double d = std::abs(static_cast<double>(hm.distance[i]) - hv.distance[i]);
        if (d > 0.05) ++beyondVoxel;
        else worst = std::max(worst, d);
      }
      std::printf("%s at %s: %zu rays, %zu hits in both scenes, %zu hit/miss disagreements, %zu differ by > 5 cm, "
                  "the rest within %.2g m; bare rtcIntersect1 differs from MeshScene on %zu rays\n",
                  kScannerNames[s], kStationNames[st], r.dirs.size(), hits, hitMiss, beyondVoxel, worst, bareDiffer);
    }
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  bool doReport = true;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-report") == 0) doReport = false;
    else args.push_back(argv[i]);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  if (doReport) report();
  // Build every scene and ray set before timing anything, then give Embree's build threads a
  // moment to go to sleep.
  (void)meshScene();
  (void)voxelScene();
  (void)bare();
  (void)bareNotRobust();
  for (int sc = 0; sc < 2; ++sc)
    for (int st = 0; st < 2; ++st) (void)rays(sc, st);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
