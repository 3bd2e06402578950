/// \file bench_navigation.cpp
/// \brief NavigableSpace (section 3 of the paper) against its naive peer and against Recast.
///
/// Inputs, built once per process and deterministic:
///  - the apartment (datasets/apartment/apartment.boxes, 208 x 240 x 98 at 5 cm);
///  - a synthetic office-size grid, 519 x 674 x 196 at 0.0455 m (the paper's Arboretum resolution):
///    three storeys of slabs, outer walls with windows and an entrance, a 4 x 5 grid of rooms per
///    storey with a doorway in every wall segment, a desk per room, and two straight staircases
///    (13 steps of 5 voxels) through holes in the slabs, with railings;
///  - an 80 x 80 x 98 crop of the apartment around the stairs, for the direct convolution.
///
/// Before the benchmarks the program prints a report (skip it with --no-report, or run only it
/// with --report-only):
///  1. peak memory: each case runs in a forked child, which builds its input, resets the peak RSS
///     (echo 5 > /proc/self/clear_refs) and reads VmHWM after the step;
///  2. the agreement of findFloorCandidates with the direct convolution (the crop, both modes, and
///     the whole apartment with the early-exit mode); a mismatch aborts the program;
///  3. the apartment's navigable floor against Recast's walkable spans, per storey.
///
/// Benchmarks report wall and CPU time (single-threaded code). Recast on the office-size grid
/// (about 4 s per run for the mesh and as much for the pipeline) is registered only with
/// --office-recast; the report times it once in its memory child.

#include <benchmark/benchmark.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <voxnav/builders/box_script.h>
#include <voxnav/io/text_file.h>
#include <voxnav/core/memory.h>
#include <voxnav/core/voxel_surface.h>
#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/navigation/routes.h>

#include "bench_memory.h"
#include "direct_kernel.h"
#include "recast_walkable.h"

namespace {

using voxnav::GridGeometry;
using voxnav::VoxelModel;
using ModelPtr = std::shared_ptr<const VoxelModel>;

const std::string kScript = std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/apartment.boxes";

// ---------------------------------------------------------------------------------------------
// Inputs

VoxelModel buildApartment() { return voxnav::rasterizeBoxes(voxnav::evaluateBoxScriptFile(kScript, voxnav::io::tryReadTextFile)); }

/// Sets voxels [x0, x1) x [y0, y1) x [z0, z1) (voxel indices, clipped to the grid) to v.
void fill(VoxelModel& m, int x0, int x1, int y0, int y1, int z0, int z1, std::uint8_t v) {
  const Eigen::Vector3i d = m.dims();
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), z0 = std::max(z0, 0);
  x1 = std::min(x1, d.x()), y1 = std::min(y1, d.y()), z1 = std::min(z1, d.z());
  for (int z = z0; z < z1; ++z) {
    for (int y = y0; y < y1; ++y) {
      if (x0 < x1) std::memset(&m.at(x0, y, z), v, static_cast<std::size_t>(x1 - x0));
    }
  }
}

/// The office-size grid, in voxel units (0.0455 m): floor tops at z = 4, 69, 134 (slabs of 4
/// voxels under them), 61 voxels (2.78 m) of clear height, roof slab z 192-195 (the grid's top).
/// For the pedestrian at 0.0455 m the kernel is stick 5, cylinder 35, disk 9 voxels, layer 7.
VoxelModel buildOffice() {
  const int nx = 519, ny = 674, nz = 196;
  VoxelModel m(GridGeometry({nx, ny, nz}, {0.0, 0.0, 0.0}, 0.0455), voxnav::kAir);
  const std::uint8_t H = voxnav::kHard, A = voxnav::kAir;
  const int floorTop[3] = {4, 69, 134};
  const int clear = 61, door = 46, doorWidth = 20;
  const int outer = 5, inner = 3;
  const int wallX[3] = {130, 260, 390};       // interior walls x .. x + 3
  const int wallY[4] = {135, 270, 405, 540};  // interior walls y .. y + 3

  for (int f : floorTop) fill(m, 0, nx, 0, ny, f - 4, f, H);  // slabs
  fill(m, 0, nx, 0, ny, nz - 4, nz, H);                       // roof
  fill(m, 0, outer, 0, ny, 0, nz, H);                         // outer walls
  fill(m, nx - outer, nx, 0, ny, 0, nz, H);
  fill(m, 0, nx, 0, outer, 0, nz, H);
  fill(m, 0, nx, ny - outer, ny, 0, nz, H);

  // Segment boundaries between the walls (clear spans inside the outer walls).
  std::vector<std::pair<int, int>> spanX{{outer, wallX[0]}}, spanY{{outer, wallY[0]}};
  for (int i = 0; i < 3; ++i) spanX.emplace_back(wallX[i] + inner, i + 1 < 3 ? wallX[i + 1] : nx - outer);
  for (int i = 0; i < 4; ++i) spanY.emplace_back(wallY[i] + inner, i + 1 < 4 ? wallY[i + 1] : ny - outer);

  for (int f : floorTop) {
    for (int x : wallX) fill(m, x, x + inner, outer, ny - outer, f, f + clear, H);
    for (int y : wallY) fill(m, outer, nx - outer, y, y + inner, f, f + clear, H);
    // A doorway in the middle of every wall segment.
    for (int x : wallX) {
      for (auto [y0, y1] : spanY) {
        const int c = (y0 + y1) / 2;
        fill(m, x, x + inner, c - doorWidth / 2, c + doorWidth / 2, f, f + door, A);
      }
    }
    for (int y : wallY) {
      for (auto [x0, x1] : spanX) {
        const int c = (x0 + x1) / 2;
        fill(m, c - doorWidth / 2, c + doorWidth / 2, y, y + inner, f, f + door, A);
      }
    }
    // Windows (sill 0.91 m, head 2.09 m, 1.82 m wide) in the outer walls of every room.
    for (auto [x0, x1] : spanX) {
      const int c = (x0 + x1) / 2;
      fill(m, c - 20, c + 20, 0, outer, f + 20, f + door, A);
      fill(m, c - 20, c + 20, ny - outer, ny, f + 20, f + door, A);
    }
    for (auto [y0, y1] : spanY) {
      const int c = (y0 + y1) / 2;
      fill(m, 0, outer, c - 20, c + 20, f + 20, f + door, A);
      fill(m, nx - outer, nx, c - 20, c + 20, f + 20, f + door, A);
    }
    // A desk (1.50 x 0.82 m, 0.73 m high) in every room, north-east of its centre.
    for (auto [x0, x1] : spanX) {
      for (auto [y0, y1] : spanY) {
        const int cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
        fill(m, cx + 10, cx + 43, cy + 20, cy + 38, f, f + 16, H);
      }
    }
  }
  // The entrance: a 1.0 m door in the east facade of the ground floor (opening out of the grid).
  fill(m, nx - outer, nx, 330, 352, floorTop[0], floorTop[0] + door, A);

  // Two staircases in the west room of the second row, climbing +x from x = 20: storey 0 -> 1 in
  // y 150-173, storey 1 -> 2 in y 190-213. 13 steps of 5 voxels (0.23 m) rise and 6 voxels
  // (0.27 m) tread, solid down to the slab; the 13th is flush with the upper floor. The slab
  // above the run is open and the upper floor has a 1.0 m railing around the hole (not at the top
  // step's end, x = 98, where one walks off).
  const int bands[2] = {150, 190};
  for (int s = 0; s < 2; ++s) {
    const int y0 = bands[s], y1 = bands[s] + 24, f = floorTop[s], up = floorTop[s + 1];
    fill(m, 20, 98, y0, y1, up - 4, up, A);  // the hole
    for (int k = 1; k <= 13; ++k) fill(m, 20 + 6 * (k - 1), 20 + 6 * k, y0, y1, f, f + 5 * k, H);
    fill(m, 18, 98, y0 - 2, y0, up, up + 22, H);  // railings
    fill(m, 18, 98, y1, y1 + 2, up, up + 22, H);
    fill(m, 18, 20, y0 - 2, y1 + 2, up, up + 22, H);
  }
  return m;
}

/// A copy of the box [lo, lo + size) of `m` (voxel indices), with the matching origin.
VoxelModel cropModel(const VoxelModel& m, const Eigen::Vector3i& lo, const Eigen::Vector3i& size) {
  const GridGeometry& g = m.geometry();
  VoxelModel c(GridGeometry(size, g.corner(lo), g.voxelSize), voxnav::kAir);
  for (int z = 0; z < size.z(); ++z) {
    for (int y = 0; y < size.y(); ++y) {
      std::memcpy(&c.at(0, y, z), &m.at(lo.x(), lo.y() + y, lo.z() + z), static_cast<std::size_t>(size.x()));
    }
  }
  return c;
}

const ModelPtr& apartment() {
  static const ModelPtr m = std::make_shared<const VoxelModel>(buildApartment());
  return m;
}
const ModelPtr& office() {
  static const ModelPtr m = std::make_shared<const VoxelModel>(buildOffice());
  return m;
}
/// 80 x 80 x 98 voxels around the stairs (x 1.0-5.0 m, y 4.0-8.0 m): the stairs, the nook with the
/// wardrobe, parts of the hall, the hobby room, the landing and the living room above.
const Eigen::Vector3i kCropLo{20, 80, 0}, kCropSize{80, 80, 98};
const ModelPtr& apartmentCrop() {
  static const ModelPtr m = std::make_shared<const VoxelModel>(cropModel(*apartment(), kCropLo, kCropSize));
  return m;
}

voxnav::ActorKernel pedestrianKernel(const VoxelModel& m) {
  return voxnav::ActorKernel::of(voxnav::Actor::pedestrian(), m.geometry().voxelSize);
}

/// Recast's parameters for our kernel: cs = ch = voxel size, walkableHeight = the kernel's air
/// (36 at 5 cm), walkableClimb = the stick (5), walkableRadius = the disk's reach (4).
voxnav::bench::RecastWalkableParams recastParams(const VoxelModel& m) {
  const voxnav::ActorKernel k = pedestrianKernel(m);
  voxnav::bench::RecastWalkableParams p;
  p.cellSize = p.cellHeight = static_cast<float>(m.geometry().voxelSize);
  p.walkableSlopeAngle = 45.0f;
  p.walkableHeight = k.air();
  p.walkableClimb = k.stick;
  p.walkableRadius = k.reach();
  return p;
}

// ---------------------------------------------------------------------------------------------
// Memory

using voxnav::bench::inChild;
using voxnav::bench::residentBytes;
using voxnav::bench::resetPeakResident;

/// One line of the memory table: input resident, then the peak during `step`.
void measurePeak(const char* name, const std::function<VoxelModel()>& build,
                 const std::function<std::string(const ModelPtr&)>& step) {
  inChild("bench_navigation", [&] {
    const ModelPtr model = std::make_shared<const VoxelModel>(build());
    const double voxels = static_cast<double>(model->geometry().voxelCount());
    const std::size_t before = residentBytes();
    const bool reset = resetPeakResident();
    const auto start = std::chrono::steady_clock::now();
    const std::string note = step(model);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t peak = voxnav::peakResidentBytes();
    std::printf(
        "  %-36s %6.1f M voxels  resident before %7.1f MB  peak %7.1f MB = %5.2f B/voxel  (+%5.2f B/voxel)%s  %.3f s "
        "once: %s\n",
        name, voxels / 1e6, static_cast<double>(before) / 1048576.0, static_cast<double>(peak) / 1048576.0,
        static_cast<double>(peak) / voxels, (static_cast<double>(peak) - static_cast<double>(before)) / voxels,
        reset ? "" : " [peak not reset]", seconds, note.c_str());
  });
}

std::string navigate(const ModelPtr& model) {
  voxnav::NavigableSpace nav;
  nav.setInputGrid(model);
  voxnav::NavigableSpaceResult r;
  nav.compute(r);
  char buf[160];
  std::snprintf(buf, sizeof buf, "floor %.1f m^2, %zu candidates, %zu components, %.3f s", r.floorArea(), r.candidates,
                r.components.size(), r.seconds);
  return buf;
}

/// The whole navigation: navigable space, the distance field from one exit on the ground floor
/// (near the west wall, half-way along y), and 20 routes from random navigable floor voxels.
std::string wholeNavigation(const ModelPtr& model) {
  voxnav::NavigableSpace nav;
  nav.setInputGrid(model);
  auto space = std::make_shared<voxnav::NavigableSpaceResult>();
  nav.compute(*space);
  const voxnav::GridGeometry& g = model->geometry();
  Eigen::Vector3d exit = space->geometry.center(space->floor().front());
  if (g.dims.x() > 400) exit = {1.0, 0.5 * g.extent().y(), 5 * g.voxelSize};  // the office: west side, ground floor
  else exit = {10.125, 5.125, 0.10};                                          // the apartment's entrance
  voxnav::DistanceField df;
  df.setInputSpace(space);
  df.addExit(exit);
  auto field = std::make_shared<voxnav::DistanceFieldResult>();
  df.compute(*field);
  voxnav::RoutePlanner rp;
  rp.setInputField(field);
  const auto t = std::chrono::steady_clock::now();
  const auto routes = rp.routes(rp.randomSources(20, 1));
  const double routeSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  std::size_t reached = 0;
  for (const auto& r : routes) reached += r.reached ? 1 : 0;
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "space %.3f s (%zu navigable voxels), field %.3f s (%zu reached, max %.1f m), 20 routes %.3f s (%zu reached)",
                space->seconds, space->space.voxelCount(), field->seconds, field->reachable, field->maxDistance, routeSeconds,
                reached);
  return buf;
}

std::string candidatesOnly(const ModelPtr& model) {
  const auto c = voxnav::findFloorCandidates(*model, voxnav::ClassScheme::Model, pedestrianKernel(*model),
                                             voxnav::NavigableSpace::Mode::Actor);
  return std::to_string(c.size()) + " candidates";
}

std::string recastWalkable(const ModelPtr& model) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  voxnav::bench::RecastWalkable rw;
  {
    const voxnav::TriangleMesh mesh = voxnav::voxelSurfaceMesh(*model, voxnav::kHard);
    rw.setInputMesh(mesh, model->geometry());
  }
  const auto t1 = Clock::now();
  rw.setParameters(recastParams(*model));
  rw.setCollectSpans(false);
  voxnav::bench::RecastWalkableResult r;
  rw.compute(r);
  const auto t2 = Clock::now();
  char buf[200];
  std::snprintf(buf, sizeof buf, "mesh %.3f s + Recast %.3f s; %zu triangles, %.1f m^2 walkable",
                std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(),
                r.triangles, r.area());
  return buf;
}

void memoryReport() {
  std::printf("Peak memory (each line a forked child; B/voxel = peak RSS / grid voxels; + = growth during the step)\n");
  measurePeak("apartment NavigableSpace::compute", buildApartment, navigate);
  measurePeak("apartment findFloorCandidates", buildApartment, candidatesOnly);
  measurePeak("apartment Recast (mesh + walkable)", buildApartment, recastWalkable);
  measurePeak("office NavigableSpace::compute", buildOffice, navigate);
  measurePeak("apartment whole navigation", buildApartment, wholeNavigation);
  measurePeak("office whole navigation", buildOffice, wholeNavigation);
  measurePeak("office findFloorCandidates", buildOffice, candidatesOnly);
  measurePeak("office Recast (mesh + walkable)", buildOffice, recastWalkable);
  // The storeys of the office, for the record.
  inChild("bench_navigation", [] {
    const ModelPtr model = std::make_shared<const VoxelModel>(buildOffice());
    voxnav::NavigableSpace nav;
    nav.setInputGrid(model);
    voxnav::NavigableSpaceResult r;
    nav.compute(r);
    std::printf("  office: %s; navigable floor %.2f m^2:", model->geometry().describe().c_str(), r.floorArea());
    for (const auto& s : r.storeys()) {
      if (std::isnan(s.floorZ))
        std::printf("  stairs/other %.2f m^2", s.area);
      else
        std::printf("  z %.3f m: %.2f m^2", s.floorZ, s.area);
    }
    std::printf("\n");
  });
}

// ---------------------------------------------------------------------------------------------
// Agreement with the direct convolution

void requireAgreement(const VoxelModel& m, voxnav::bench::DirectMode mode, const char* what, bool print) {
  const voxnav::ActorKernel k = pedestrianKernel(m);
  const auto ours = voxnav::findFloorCandidates(m, voxnav::ClassScheme::Model, k, voxnav::NavigableSpace::Mode::Actor);
  const auto direct = voxnav::bench::directFloorCandidates(m, voxnav::ClassScheme::Model, k, mode);
  if (ours != direct) {
    std::size_t first = 0;
    while (first < ours.size() && first < direct.size() && ours[first] == direct[first]) ++first;
    std::fprintf(stderr,
                 "bench_navigation: findFloorCandidates and the direct convolution disagree on %s: %zu vs %zu "
                 "candidates, first difference at index %zu\n",
                 what, ours.size(), direct.size(), first);
    std::exit(EXIT_FAILURE);
  }
  if (print) std::printf("  %-52s agree: %zu candidates (%d kernel taps)\n", what, ours.size(), k.taps());
}

/// Checks the crop once per process (printing the result when `print`).
bool cropChecked = false;
void checkCrop(bool print = false) {
  if (cropChecked) return;
  requireAgreement(*apartmentCrop(), voxnav::bench::DirectMode::FullConvolution, "apartment crop, full convolution",
                   print);
  requireAgreement(*apartmentCrop(), voxnav::bench::DirectMode::StopAtFirstBlocked, "apartment crop, first blocked tap",
                   print);
  cropChecked = true;
}

void agreementReport() {
  std::printf("Floor candidates: findFloorCandidates vs the direct convolution (abort on any difference)\n");
  checkCrop(true);
  requireAgreement(*apartment(), voxnav::bench::DirectMode::StopAtFirstBlocked, "whole apartment, first blocked tap",
                   true);
}

// ---------------------------------------------------------------------------------------------
// Ours against Recast, per storey

void recastReport() {
  const VoxelModel& m = *apartment();
  const GridGeometry& g = m.geometry();
  const double s = g.voxelSize, cell = s * s;
  voxnav::NavigableSpace nav;
  nav.setInputGrid(apartment());
  voxnav::NavigableSpaceResult ours;
  nav.compute(ours);

  const voxnav::TriangleMesh mesh = voxnav::voxelSurfaceMesh(m, voxnav::kHard);
  voxnav::bench::RecastWalkable rw;
  rw.setInputMesh(mesh, g);
  rw.setParameters(recastParams(m));
  voxnav::bench::RecastWalkableResult rc;
  rw.compute(rc);

  // Levels: our storeys (heights with >= 5 % of the floor), and the roof (the grid's top face).
  std::vector<double> levels;
  for (const auto& st : ours.storeys()) {
    if (!std::isnan(st.floorZ)) levels.push_back(st.floorZ);
  }
  levels.push_back(g.maxCorner().z());
  const double window = 1.5 * s;  // a span belongs to a level when its floor is within 1.5 cells
  auto bucketOf = [&](double z) {
    for (std::size_t i = 0; i < levels.size(); ++i) {
      if (std::abs(z - levels[i]) < window) return static_cast<int>(i);
    }
    return static_cast<int>(levels.size());  // stairs / other
  };
  const std::size_t nb = levels.size() + 1,
                    columns = static_cast<std::size_t>(g.dims.x()) * static_cast<std::size_t>(g.dims.y());
  std::vector<std::vector<std::uint8_t>> inOurs(nb, std::vector<std::uint8_t>(columns, 0)), inRecast = inOurs;
  std::vector<std::size_t> nOurs(nb, 0), nRecast(nb, 0);
  for (const Eigen::Vector3i& v : ours.floor()) {
    const int b = bucketOf(g.origin.z() + (v.z() + 1) * s);
    ++nOurs[static_cast<std::size_t>(b)];
    inOurs[static_cast<std::size_t>(b)][static_cast<std::size_t>(v.x() + g.dims.x() * v.y())] = 1;
  }
  std::map<int, std::size_t> recastHeights;
  for (const auto& sp : rc.walkable) {
    const int b = bucketOf(rc.floorZ(sp.floorCell));
    ++nRecast[static_cast<std::size_t>(b)];
    inRecast[static_cast<std::size_t>(b)][static_cast<std::size_t>(sp.x + g.dims.x() * sp.y)] = 1;
    ++recastHeights[sp.floorCell];
  }

  std::printf(
      "Apartment: our navigable floor vs Recast's walkable spans (cs = ch = %.2f m, walkableHeight %d, climb %d, "
      "radius %d; %zu triangles, %zu marked walkable)\n",
      s, rw.parameters().walkableHeight, rw.parameters().walkableClimb, rw.parameters().walkableRadius, rc.triangles,
      rc.walkableTriangles);
  std::printf("  %-26s %10s %10s %10s %10s %10s\n", "level (floor height)", "ours m^2", "Recast m^2", "both m^2",
              "ours only", "Recast only");
  for (std::size_t b = 0; b < nb; ++b) {
    std::size_t both = 0, oursOnly = 0, recastOnly = 0;
    for (std::size_t c = 0; c < columns; ++c) {
      const bool o = inOurs[b][c] != 0, r = inRecast[b][c] != 0;
      both += o && r ? 1 : 0;
      oursOnly += o && !r ? 1 : 0;
      recastOnly += !o && r ? 1 : 0;
    }
    char label[64];
    if (b < levels.size())
      std::snprintf(label, sizeof label, "%s %.2f m +- %.3f", b + 1 == levels.size() ? "roof" : "storey", levels[b],
                    window);
    else
      std::snprintf(label, sizeof label, "stairs / other");
    std::printf("  %-26s %10.2f %10.2f %10.2f %10.2f %10.2f\n", label, static_cast<double>(nOurs[b]) * cell,
                static_cast<double>(nRecast[b]) * cell, static_cast<double>(both) * cell,
                static_cast<double>(oursOnly) * cell, static_cast<double>(recastOnly) * cell);
  }
  std::printf("  %-26s %10.2f %10.2f\n", "total", ours.floorArea(), rc.area());
  std::printf("  ours: storeys():");
  for (const auto& st : ours.storeys()) {
    if (std::isnan(st.floorZ))
      std::printf("  rest %.2f m^2", st.area);
    else
      std::printf("  z %.2f m %.2f m^2", st.floorZ, st.area);
  }
  std::size_t rejectedFloor = 0;
  for (const auto& c : ours.components) rejectedFloor += c.kept ? 0 : c.floorVoxels;
  std::printf("; floorArea() %.2f m^2; %zu candidates (%.2f m^2); %zu layer components, not kept: %.2f m^2 of floor\n",
              ours.floorArea(), ours.candidates, static_cast<double>(ours.candidates) * cell, ours.components.size(),
              static_cast<double>(rejectedFloor) * cell);
  std::printf(
      "  Recast: %zu open spans before erosion (%.2f m^2), %zu walkable after; floor heights with >= 1 %% of them:",
      rc.openSpans, static_cast<double>(rc.openSpans) * cell, rc.walkableSpans);
  for (const auto& [h, n] : recastHeights) {
    if (static_cast<double>(n) >= 0.01 * static_cast<double>(rc.walkableSpans))
      std::printf("  %.2f m: %.2f m^2", rc.floorZ(h), static_cast<double>(n) * cell);
  }
  std::printf("\n");
}

// ---------------------------------------------------------------------------------------------
// Benchmarks

void BM_NavigableSpace(benchmark::State& state, const ModelPtr& (*input)()) {
  const ModelPtr& model = input();
  voxnav::NavigableSpaceResult r;
  for (auto _ : state) {
    voxnav::NavigableSpace nav;
    nav.setInputGrid(model);
    nav.compute(r);
    benchmark::DoNotOptimize(r.floorVoxels);
  }
  state.counters["floor_m2"] = r.floorArea();
  state.counters["candidates"] = static_cast<double>(r.candidates);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(model->geometry().voxelCount()));
}
BENCHMARK_CAPTURE(BM_NavigableSpace, apartment, apartment)->Unit(benchmark::kMillisecond)->MinTime(0.2);

void BM_FloorCandidates(benchmark::State& state, const ModelPtr& (*input)()) {
  const ModelPtr& model = input();
  const voxnav::ActorKernel k = pedestrianKernel(*model);
  std::size_t n = 0;
  for (auto _ : state) {
    const auto c =
        voxnav::findFloorCandidates(*model, voxnav::ClassScheme::Model, k, voxnav::NavigableSpace::Mode::Actor);
    n = c.size();
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["candidates"] = static_cast<double>(n);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(model->geometry().voxelCount()));
}
BENCHMARK_CAPTURE(BM_FloorCandidates, apartment, apartment)->Unit(benchmark::kMillisecond)->MinTime(0.2);

// The crop: ours against the direct convolution (agreement checked before timing).
void BM_CropFloorCandidates(benchmark::State& state) {
  checkCrop();
  const VoxelModel& m = *apartmentCrop();
  const voxnav::ActorKernel k = pedestrianKernel(m);
  for (auto _ : state) {
    const auto c = voxnav::findFloorCandidates(m, voxnav::ClassScheme::Model, k, voxnav::NavigableSpace::Mode::Actor);
    benchmark::DoNotOptimize(c.data());
  }
}
BENCHMARK(BM_CropFloorCandidates)->Unit(benchmark::kMillisecond)->MinTime(0.2);

void BM_CropDirect(benchmark::State& state, voxnav::bench::DirectMode mode) {
  checkCrop();
  const VoxelModel& m = *apartmentCrop();
  const voxnav::ActorKernel k = pedestrianKernel(m);
  for (auto _ : state) {
    const auto c = voxnav::bench::directFloorCandidates(m, voxnav::ClassScheme::Model, k, mode);
    benchmark::DoNotOptimize(c.data());
  }
}
BENCHMARK_CAPTURE(BM_CropDirect, full_convolution, voxnav::bench::DirectMode::FullConvolution)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.2);
BENCHMARK_CAPTURE(BM_CropDirect, first_blocked_tap, voxnav::bench::DirectMode::StopAtFirstBlocked)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.2);

// Recast: mesh extraction (voxelSurfaceMesh + the copy into Recast's y-up arrays) and the
// walkable pipeline (heightfield, mark, rasterize, filters, compact heightfield, erosion).
void BM_RecastMesh(benchmark::State& state, const ModelPtr& (*input)()) {
  const ModelPtr& model = input();
  std::size_t triangles = 0;
  for (auto _ : state) {
    const voxnav::TriangleMesh mesh = voxnav::voxelSurfaceMesh(*model, voxnav::kHard);
    voxnav::bench::RecastWalkable rw;
    rw.setInputMesh(mesh, model->geometry());
    triangles = mesh.triangles.size();
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK_CAPTURE(BM_RecastMesh, apartment, apartment)->Unit(benchmark::kMillisecond)->MinTime(0.2);

void BM_RecastWalkable(benchmark::State& state, const ModelPtr& (*input)()) {
  const ModelPtr& model = input();
  voxnav::bench::RecastWalkable rw;
  {
    const voxnav::TriangleMesh mesh = voxnav::voxelSurfaceMesh(*model, voxnav::kHard);
    rw.setInputMesh(mesh, model->geometry());
  }
  rw.setParameters(recastParams(*model));
  rw.setCollectSpans(false);
  voxnav::bench::RecastWalkableResult r;
  for (auto _ : state) {
    rw.compute(r);
    benchmark::DoNotOptimize(r.walkableSpans);
  }
  state.counters["walkable_m2"] = r.area();
  state.counters["triangles"] = static_cast<double>(r.triangles);
}
BENCHMARK_CAPTURE(BM_RecastWalkable, apartment, apartment)->Unit(benchmark::kMillisecond)->MinTime(0.2);

// The office-size grid last: building it (about a second) happens on first use.
BENCHMARK_CAPTURE(BM_NavigableSpace, office, office)->Unit(benchmark::kMillisecond)->MinTime(0.2);
BENCHMARK_CAPTURE(BM_FloorCandidates, office, office)->Unit(benchmark::kMillisecond)->MinTime(0.2);
// Recast on the office (about 4 s per run each) only with --office-recast: see main().

}  // namespace

int main(int argc, char** argv) {
  const voxnav::bench::ReportFlags flags = voxnav::bench::parseReportFlags(argc, argv);
  const bool report = flags.report, benchmarks = flags.benchmarks;
  bool officeRecast = false;
  std::vector<char*> args;
  for (char* a : flags.rest) {
    if (std::strcmp(a, "--office-recast") == 0) officeRecast = true;
    else args.push_back(a);
  }
  if (officeRecast) {
    benchmark::RegisterBenchmark("BM_RecastMesh/office", BM_RecastMesh, office)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    benchmark::RegisterBenchmark("BM_RecastWalkable/office", BM_RecastWalkable, office)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  if (report) {
    memoryReport();  // first: the children are forked before anything is cached in this process
    agreementReport();
    recastReport();
    std::printf("\n");
    std::fflush(stdout);
  }
  if (!benchmarks) return 0;
  return voxnav::bench::runBenchmarks(args);
}
