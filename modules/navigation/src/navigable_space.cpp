/// \file navigable_space.cpp
/// \brief The paper's navigable space (section 3) without a 3D convolution.
///
/// What: floor candidates (hard voxels under which the actor's kernel is free), the layer above
/// them, its connected components, and the kept component's floor and layer.
///
/// How (Actor mode): one sweep from the top slice down. Per column two integers are kept: the
/// lowest blocking voxel at or above z + 1 (the stick's bottom) and at or above z + stick + 1 (the
/// cylinder's bottom); moving down one slice updates each in O(1). In slice z, a hard voxel passes
/// the stick test when the first is above z + stick; a column's cylinder is blocked when the second
/// is at most z + stick + cylinderHeight. The disk test ORs that flag over a digital disk: the disk
/// is decomposed into rows dy = -R..R of half-width w(dy), and row prefix sums of the flag answer
/// each row in O(1), so a candidate costs 2R+1 lookups instead of the kernel's 2,144 taps. The
/// prefix sums of a slice are built only when the slice has a hard voxel that passed the stick test.
/// Layers become vertical runs (ColumnRuns), labelled by union-find over runs
/// (labelRunComponents): the cost after the sweep is O(candidates), not O(grid voxels).
///
/// Time O(grid voxels + candidates * (2R+1)); memory O(columns) + O(candidates).
/// Reference: Gorte, Zlatanova, Fadli, "Navigation in indoor voxel models", section 3.

#include <voxnav/navigation/navigable_space.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace voxnav {
namespace {

constexpr int kNone = std::numeric_limits<int>::max();

/// Whether voxel values block and are floors, and what lies outside the grid.
struct Classes {
  ClassScheme scheme;
  bool outsideBlocks;
  [[nodiscard]] bool blocks(std::uint8_t v) const { return isBlocking(v, scheme); }
  [[nodiscard]] bool floor(std::uint8_t v) const { return isHard(v, scheme); }
};

std::vector<Eigen::Vector3i> actorCandidates(const VoxelModel& model, const Classes& cls, const ActorKernel& k) {
  const GridGeometry& g = model.geometry();
  const int nx = g.dims.x(), ny = g.dims.y(), nz = g.dims.z();
  const int S = k.stick, top = k.air(), R = k.reach();
  const std::size_t columns = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  const std::uint8_t* v = model.data();
  const std::size_t slice = columns;
  auto blockAt = [&](std::size_t c, int z) {
    return z >= nz ? cls.outsideBlocks : cls.blocks(v[c + slice * static_cast<std::size_t>(z)]);
  };
  // Next blocking voxel at or above the stick's bottom (z + 1) and the cylinder's bottom (z + S + 1).
  std::vector<int> nbAxis(columns, cls.outsideBlocks ? nz : kNone);
  std::vector<int> nbCyl(columns, cls.outsideBlocks ? nz + S : kNone);
  // Padded prefix sums over the "cylinder blocked" flag: rows y = -R .. ny + R - 1, columns x = -R .. nx + R - 1.
  const int pw = nx + 2 * R + 1, ph = ny + 2 * R;
  std::vector<std::int32_t> prefix(static_cast<std::size_t>(pw) * static_cast<std::size_t>(ph), 0);
  const std::int32_t outsideFlag = cls.outsideBlocks ? 1 : 0;
  std::vector<Eigen::Vector3i> out;
  std::vector<std::uint8_t> axisOk(columns, 0);
  for (int z = nz - 1; z >= 0; --z) {
    const std::uint8_t* s = v + slice * static_cast<std::size_t>(z);
    // The candidates of this slice whose axis is free, and their bounding rectangle: the disk
    // sums are needed only there (floors are a few slices, and small in most of them).
    int minX = nx, maxX = -1, minY = ny, maxY = -1;
    for (int y = 0; y < ny; ++y) {
      const std::size_t rowStart = static_cast<std::size_t>(nx) * static_cast<std::size_t>(y);
      for (int x = 0; x < nx; ++x) {
        const std::size_t c = rowStart + static_cast<std::size_t>(x);
        const bool ok = cls.floor(s[c]) && nbAxis[c] > z + S;
        axisOk[c] = ok ? 1 : 0;
        if (ok) {
          minX = std::min(minX, x);
          maxX = std::max(maxX, x);
          minY = std::min(minY, y);
          maxY = std::max(maxY, y);
        }
      }
    }
    if (maxX >= 0) {
      const int limit = z + top;  // the cylinder spans z + S + 1 .. z + top
      // Padded rows py = y + R for y in [minY - R, maxY + R]; in each, prefix sums over padded
      // columns px in [minX, maxX + 2R] (x = px - R), stored from index minX (row[minX] = 0).
      for (int py = minY; py <= maxY + 2 * R; ++py) {
        const int y = py - R;
        std::int32_t* row = prefix.data() + static_cast<std::size_t>(py) * static_cast<std::size_t>(pw);
        row[minX] = 0;
        const bool rowOutside = y < 0 || y >= ny;
        const int* nb = rowOutside ? nullptr : nbCyl.data() + static_cast<std::size_t>(nx) * static_cast<std::size_t>(y);
        for (int px = minX; px <= maxX + 2 * R; ++px) {
          const int x = px - R;
          const std::int32_t flag = rowOutside || x < 0 || x >= nx ? outsideFlag : (nb[x] <= limit ? 1 : 0);
          row[px + 1] = row[px] + flag;
        }
      }
      for (int y = minY; y <= maxY; ++y) {
        for (int x = minX; x <= maxX; ++x) {
          const std::size_t c = static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(y);
          if (!axisOk[c]) continue;
          bool blocked = false;
          for (int dy = -R; dy <= R && !blocked; ++dy) {
            const int w = k.halfWidth[static_cast<std::size_t>(dy + R)];
            const std::int32_t* row = prefix.data() + static_cast<std::size_t>(y + dy + R) * static_cast<std::size_t>(pw);
            // padded column of x - w is x - w + R; the sum over [x - w, x + w] is row[x + w + R + 1] - row[x - w + R]
            blocked = row[x + w + R + 1] - row[x - w + R] > 0;
          }
          if (!blocked) out.emplace_back(x, y, z);
        }
      }
    }
    // Move the two levels down by one voxel for slice z - 1.
    for (std::size_t c = 0; c < columns; ++c) {
      if (cls.blocks(s[c])) nbAxis[c] = z;
      if (blockAt(c, z + S)) nbCyl[c] = z + S;
    }
  }
  return out;
}

std::vector<Eigen::Vector3i> airLayerCandidates(const VoxelModel& model, const Classes& cls) {
  const GridGeometry& g = model.geometry();
  const int nx = g.dims.x(), ny = g.dims.y(), nz = g.dims.z();
  std::vector<Eigen::Vector3i> out;
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        if (!cls.floor(model.at(x, y, z))) continue;
        const bool above = z + 1 < nz ? cls.blocks(model.at(x, y, z + 1)) : cls.outsideBlocks;
        if (!above) out.emplace_back(x, y, z);
      }
    }
  }
  return out;
}

}  // namespace

std::vector<Eigen::Vector3i> findFloorCandidates(const VoxelModel& model, ClassScheme scheme, const ActorKernel& kernel,
                                                 NavigableSpace::Mode mode) {
  const Classes cls{scheme, scheme == ClassScheme::Carved};
  std::vector<Eigen::Vector3i> c =
      mode == NavigableSpace::Mode::Actor ? actorCandidates(model, cls, kernel) : airLayerCandidates(model, cls);
  const long nx = model.dims().x();
  std::sort(c.begin(), c.end(), [nx](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    const long ca = a.x() + nx * a.y(), cb = b.x() + nx * b.y();
    return ca != cb ? ca < cb : a.z() < b.z();
  });
  return c;
}

void NavigableSpace::validate() const {
  validateInput();
  if (mode_ != Mode::Actor && mode_ != Mode::AirLayer) badParameter("mode", "is not Actor or AirLayer");
  if (conn_ != Connectivity::Face6 && conn_ != Connectivity::Edge18 && conn_ != Connectivity::Vertex26) {
    badParameter("connectivity", "must be 6, 18 or 26, got " + std::to_string(static_cast<int>(conn_)));
  }
  try {
    (void)ActorKernel::of(actor_, inputVoxelSize());
  } catch (const std::invalid_argument& e) {
    badParameter("actor", "'" + actor_.name + "' is not usable at " + number(inputVoxelSize()) + " m voxels: " + e.what());
  }
  if (keep_ == Keep::ContainingSeed) {
    if (seeds_.empty()) badParameter("seed", "needs at least one point");
    for (const Eigen::Vector3d& seed : seeds_) {
      if (!seed.allFinite()) {
        badParameter("seed", "must be a finite point, got (" + number(seed.x()) + ", " + number(seed.y()) + ", " +
                                 number(seed.z()) + ")");
      }
    }
    if (!(seedTolerance_ >= 0.0)) badParameter("seedTolerance", "must be >= 0 m, got " + number(seedTolerance_));
  }
  if (keep_ == Keep::AllAboveSize && !(minArea_ >= 0.0)) badParameter("minArea", "must be >= 0 m^2, got " + number(minArea_));
}

void NavigableSpace::compute(NavigableSpaceResult& result) {
  validate();
  const auto start = std::chrono::steady_clock::now();
  const VoxelModel& model = resolveInput();
  const GridGeometry& g = model.geometry();
  const ActorKernel kernel = ActorKernel::of(actor_, g.voxelSize);
  const Classes cls{classScheme(), classScheme() == ClassScheme::Carved};
  const int nz = g.dims.z();

  const std::vector<Eigen::Vector3i> candidates = findFloorCandidates(model, classScheme(), kernel, mode_);

  // Layers as runs above each candidate: up to `layer` voxels, stopping at the first blocking one.
  ColumnRuns layers(g);
  std::vector<int> floorZ;  // per layer run
  floorZ.reserve(candidates.size());
  for (const Eigen::Vector3i& c : candidates) {
    int z1 = c.z() + 1;
    const int limit = std::min(nz, c.z() + 1 + kernel.layer);
    while (z1 < limit && !cls.blocks(model.at(c.x(), c.y(), z1))) ++z1;
    if (z1 == c.z() + 1) continue;  // no air above inside the grid: no layer, cannot connect
    const std::size_t before = layers.runCount();
    layers.append(c.x(), c.y(), c.z() + 1, z1);
    if (layers.runCount() == before) {
      throw std::logic_error("NavigableSpace: internal: touching layer runs in one column");
    }
    floorZ.push_back(c.z());
  }
  layers.finish();

  std::vector<std::uint32_t> runLabel;
  const std::vector<std::size_t> sizes = labelRunComponents(layers, conn_, runLabel);
  std::vector<LayerComponent> comps(sizes.size());
  for (std::size_t k = 0; k < sizes.size(); ++k) comps[k].layerVoxels = sizes[k];
  std::vector<bool> seen(sizes.size(), false);
  layers.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    const std::uint32_t r = static_cast<std::uint32_t>(&run - layers.runs().data());
    LayerComponent& comp = comps[runLabel[r] - 1];
    ++comp.floorVoxels;
    if (!seen[runLabel[r] - 1]) {
      seen[runLabel[r] - 1] = true;
      comp.someFloorVoxel = {x, y, floorZ[r]};
    }
  });

  // Which components to keep.
  const double cellArea = g.voxelSize * g.voxelSize;
  if (keep_ == Keep::Largest) {
    if (!comps.empty()) comps[0].kept = true;
  } else if (keep_ == Keep::AllAboveSize) {
    for (auto& c : comps) c.kept = static_cast<double>(c.floorVoxels) * cellArea >= minArea_;
  } else {
    // The component of the floor or layer voxel nearest to each seed, within the tolerance.
    for (std::size_t k = 0; k < seeds_.size(); ++k) {
      const Eigen::Vector3d& seed = seeds_[k];
      const Eigen::Vector3i sv = g.voxelOf(seed);
      const int reach = static_cast<int>(std::ceil(seedTolerance_ / g.voxelSize)) + 1;
      double best = std::numeric_limits<double>::infinity();
      std::uint32_t bestRun = ColumnRuns::npos;
      for (int y = std::max(0, sv.y() - reach); y <= std::min(g.dims.y() - 1, sv.y() + reach); ++y) {
        for (int x = std::max(0, sv.x() - reach); x <= std::min(g.dims.x() - 1, sv.x() + reach); ++x) {
          for (std::uint32_t r = layers.columnBegin(x, y); r < layers.columnEnd(x, y); ++r) {
            const auto& run = layers.runs()[r];
            const int z = std::clamp(sv.z(), floorZ[r], run.z1 - 1);
            const double d = (g.center({x, y, z}) - seed).norm();
            if (d < best) {
              best = d;
              bestRun = r;
            }
          }
        }
      }
      if (bestRun == ColumnRuns::npos || best > seedTolerance_ + 0.5 * std::sqrt(3.0) * g.voxelSize) {
        // Where the nearest floor is, over the whole model (only on this error path: O(runs)).
        double nearest = std::numeric_limits<double>::infinity();
        Eigen::Vector3d at = Eigen::Vector3d::Zero();
        layers.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
          const std::uint32_t i = static_cast<std::uint32_t>(&run - layers.runs().data());
          const Eigen::Vector3d c = g.center({x, y, floorZ[i]});
          const double d = (c - seed).norm();
          if (d < nearest) {
            nearest = d;
            at = c;
          }
        });
        const std::string what = k < seedNames_.size() ? seedNames_[k] + " at" : "the seed point";
        throw std::invalid_argument(
            "NavigableSpace: " + what + " (" + number(seed.x()) + ", " + number(seed.y()) + ", " + number(seed.z()) +
            ") is not within " + number(seedTolerance_) + " m of any navigable floor or layer voxel" +
            (std::isfinite(nearest) ? ": the nearest navigable floor voxel is " + number(nearest) + " m away, at (" +
                                          number(at.x()) + ", " + number(at.y()) + ", " + number(at.z()) +
                                          "); move the point there or allow a larger snap distance"
                                    : ": the model has no navigable floor for this actor"));
      }
      comps[runLabel[bestRun] - 1].kept = true;
    }
  }

  // The kept and the rejected space: floor voxel + layer per run.
  NavigableSpaceResult r;
  r.geometry = g;
  r.kernel = kernel;
  r.space = ColumnRuns(g);
  r.rejected = ColumnRuns(g);
  layers.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    const std::uint32_t i = static_cast<std::uint32_t>(&run - layers.runs().data());
    const bool kept = comps[runLabel[i] - 1].kept;
    ColumnRuns& dst = kept ? r.space : r.rejected;
    std::vector<std::uint8_t>& kinds = kept ? r.kind : r.rejectedKind;
    dst.append(x, y, floorZ[i], run.z1);
    kinds.push_back(static_cast<std::uint8_t>(kept ? NavLabel::Floor : NavLabel::RejectedFloor));
    kinds.insert(kinds.end(), static_cast<std::size_t>(run.z1 - run.z0),
                 static_cast<std::uint8_t>(kept ? NavLabel::Layer : NavLabel::RejectedLayer));
    if (kept) {
      ++r.floorVoxels;
      r.layerVoxels += static_cast<std::size_t>(run.z1 - run.z0);
    }
  });
  r.space.finish();
  r.rejected.finish();
  r.components = std::move(comps);
  r.candidates = candidates.size();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result = std::move(r);
}

std::vector<Eigen::Vector3i> NavigableSpaceResult::floor() const {
  std::vector<Eigen::Vector3i> out;
  out.reserve(floorVoxels);
  space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    for (int z = run.z0; z < run.z1; ++z) {
      if (kind[run.first + static_cast<std::uint32_t>(z - run.z0)] == static_cast<std::uint8_t>(NavLabel::Floor)) {
        out.emplace_back(x, y, z);
      }
    }
  });
  return out;
}

DenseGrid<std::uint8_t> NavigableSpaceResult::labels() const {
  DenseGrid<std::uint8_t> out(geometry, static_cast<std::uint8_t>(NavLabel::None));
  auto paint = [&](const ColumnRuns& set, const std::vector<std::uint8_t>& kinds) {
    set.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
      for (int z = run.z0; z < run.z1; ++z) out.at(x, y, z) = kinds[run.first + static_cast<std::uint32_t>(z - run.z0)];
    });
  };
  paint(rejected, rejectedKind);
  paint(space, kind);
  return out;
}

std::vector<StoreyArea> NavigableSpaceResult::storeys(double minShare) const {
  std::map<int, std::size_t> perZ;
  for (const auto& v : floor()) ++perZ[v.z()];
  const double cell = geometry.voxelSize * geometry.voxelSize;
  // The heights holding minShare of the floor, largest first; each joins the storey of a larger
  // one within the actor's step (kernel.stick voxels), as the actor walks between them without
  // stairs: a real floor, scanned, spreads over a few voxel heights.
  std::vector<std::pair<int, std::size_t>> levels;
  StoreyArea rest{std::numeric_limits<double>::quiet_NaN(), 0, 0.0};
  for (const auto& [z, n] : perZ) {
    if (static_cast<double>(n) >= minShare * static_cast<double>(floorVoxels)) {
      levels.emplace_back(z, n);
    } else {
      rest.voxels += n;
      rest.area += static_cast<double>(n) * cell;
    }
  }
  std::stable_sort(levels.begin(), levels.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::vector<std::pair<int, std::size_t>> groups;  // (the largest level's z, voxels)
  for (const auto& [z, n] : levels) {
    auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& q) { return std::abs(q.first - z) <= kernel.stick; });
    if (g == groups.end()) groups.emplace_back(z, n);
    else g->second += n;
  }
  std::sort(groups.begin(), groups.end());
  std::vector<StoreyArea> out;
  for (const auto& [z, n] : groups) {
    out.push_back({geometry.origin.z() + (z + 1) * geometry.voxelSize, n, static_cast<double>(n) * cell});
  }
  if (rest.voxels > 0) out.push_back(rest);
  return out;
}

FloorAgreement compareFloors(const NavigableSpaceResult& found, const NavigableSpaceResult& truth) {
  if (!(found.geometry == truth.geometry)) {
    throw std::invalid_argument("compareFloors: the grids differ: " + found.geometry.describe() + " and " +
                                truth.geometry.describe());
  }
  FloorAgreement a;
  a.found = found.floorVoxels;
  a.truth = truth.floorVoxels;
  for (const Eigen::Vector3i& v : found.floor()) a.common += truth.isFloor(v.x(), v.y(), v.z()) ? 1 : 0;
  return a;
}

}  // namespace voxnav

