/// \file routes.cpp
/// \brief Steepest descent through a distance field, and line-of-sight smoothing.
///
/// Descent costs O(route voxels * moves); smoothing O(route points * segment length / 0.25 voxel)
/// for the line-of-sight samples. Both only read the field.

#include <voxnav/navigation/routes.h>

#include <cstdio>
#include <random>
#include <stdexcept>

namespace voxnav {

void RoutePlanner::validate() const {
  if (!field_) fail("no distance field; call setInputField() first");
  if (!(tolerance_ >= 0.0) || !std::isfinite(tolerance_)) badParameter("snapTolerance", "must be >= 0 m, got " + number(tolerance_));
}

Eigen::Vector3d standingPoint(const DistanceFieldResult& field, const Eigen::Vector3i& v) {
  const GridGeometry& g = field.geometry;
  int z = v.z();
  while (z >= 0) {
    const std::uint32_t i = field.space.find(v.x(), v.y(), z);
    if (i == ColumnRuns::npos) break;
    if (field.kind[i] == static_cast<std::uint8_t>(NavLabel::Floor)) break;
    --z;
  }
  const Eigen::Vector3d c = g.center({v.x(), v.y(), z});
  return {c.x(), c.y(), c.z() + 0.5 * g.voxelSize};
}

bool lineOfSight(const DistanceFieldResult& field, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const GridGeometry& g = field.geometry;
  const Eigen::Vector3d lift(0, 0, 0.5 * g.voxelSize);
  const double len = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.25 * g.voxelSize))));
  for (int s = 0; s <= steps; ++s) {
    const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(s) / steps) + lift;
    const Eigen::Vector3i v = g.voxelOf(p);
    if (!field.space.contains(v.x(), v.y(), v.z())) return false;
  }
  return true;
}

namespace {

double polylineLength(const std::vector<Eigen::Vector3d>& p) {
  double l = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) l += (p[i] - p[i - 1]).norm();
  return l;
}

}  // namespace

Route planRoute(const DistanceFieldResult& f, const Eigen::Vector3d& from, double tolerance) {
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) {
    throw std::invalid_argument("planRoute: the snap tolerance must be >= 0 m, got " + std::to_string(tolerance));
  }
  const GridGeometry& g = f.geometry;
  Route r;
  r.from = from;
  // Start: the reachable space voxel nearest to `from` (floor voxels first when equally near).
  const Eigen::Vector3i c = g.voxelOf(from);
  const int reach = static_cast<int>(std::ceil(tolerance / g.voxelSize)) + 1;
  double best = std::numeric_limits<double>::infinity();
  std::uint32_t start = ColumnRuns::npos;
  for (int y = c.y() - reach; y <= c.y() + reach; ++y) {
    for (int x = c.x() - reach; x <= c.x() + reach; ++x) {
      if (x < 0 || y < 0 || x >= g.dims.x() || y >= g.dims.y()) continue;
      for (std::uint32_t k = f.space.columnBegin(x, y); k < f.space.columnEnd(x, y); ++k) {
        const auto& run = f.space.runs()[k];
        for (int z = std::max(run.z0, c.z() - reach); z < std::min(run.z1, c.z() + reach + 1); ++z) {
          const std::uint32_t i = run.first + static_cast<std::uint32_t>(z - run.z0);
          if (!std::isfinite(f.distance[i])) continue;
          const double d = (g.center({x, y, z}) - from).norm();
          if (d < best) {
            best = d;
            start = i;
            r.sourceVoxel = {x, y, z};
          }
        }
      }
    }
  }
  if (start == ColumnRuns::npos || best > tolerance + 0.5 * std::sqrt(3.0) * g.voxelSize) {
    char buf[160];
    if (!g.contains(c)) {
      r.why = "the start lies outside the model";
    } else if (start != ColumnRuns::npos) {
      std::snprintf(buf, sizeof buf, "the nearest navigable voxel connected to an exit is %.2f m away (more than the snap distance %.2f m)",
                    best, tolerance);
      r.why = buf;
    } else {
      std::snprintf(buf, sizeof buf,
                    "no navigable voxel connected to an exit within the snap distance %.2f m (the start is off the "
                    "navigable floor, or on a part that no exit reaches)",
                    tolerance);
      r.why = buf;
    }
    return r;
  }

  const MoveSet& moves = MoveSet::of(f.metric);
  const bool exact = !f.chamfer.empty();
  std::uint32_t i = start;
  Eigen::Vector3i v = r.sourceVoxel;
  r.fieldDistance = f.distance[i];
  r.exit = f.nearestExit[i];
  r.voxels.push_back(v);
  while (f.distance[i] > 0.0f) {
    std::uint32_t next = ColumnRuns::npos;
    Eigen::Vector3i nextV;
    for (const auto& m : moves.moves) {
      const Eigen::Vector3i w = v + m.d;
      const std::uint32_t j = f.space.find(w.x(), w.y(), w.z());
      if (j == ColumnRuns::npos) continue;
      bool crossedOk = true;
      for (const auto& o : m.crossed) crossedOk = crossedOk && f.space.contains(v.x() + o.x(), v.y() + o.y(), v.z() + o.z());
      if (!crossedOk) continue;
      const bool better = next == ColumnRuns::npos
                              ? (exact ? f.chamfer[j] < f.chamfer[i] : f.distance[j] < f.distance[i])
                              : (exact ? f.chamfer[j] < f.chamfer[next] : f.distance[j] < f.distance[next]);
      if (better) {
        next = j;
        nextV = w;
      }
    }
    if (next == ColumnRuns::npos) {
      throw std::logic_error("planRoute: internal: no descending neighbour at a voxel of distance " +
                             std::to_string(f.distance[i]));
    }
    i = next;
    v = nextV;
    r.voxels.push_back(v);
  }
  r.reached = true;

  // The standing-height polyline (consecutive repeats, from steps within a column, dropped).
  for (const auto& vox : r.voxels) {
    const Eigen::Vector3d p = standingPoint(f, vox);
    if (r.points.empty() || (p - r.points.back()).norm() > 1e-9) r.points.push_back(p);
  }
  r.length = polylineLength(r.points);

  // Greedy string pulling.
  r.smoothed.push_back(r.points.front());
  std::size_t k = 0;
  while (k + 1 < r.points.size()) {
    std::size_t j = k + 1;
    while (j + 1 < r.points.size() && lineOfSight(f, r.points[k], r.points[j + 1])) ++j;
    r.smoothed.push_back(r.points[j]);
    k = j;
  }
  r.smoothedLength = polylineLength(r.smoothed);
  return r;
}

Route RoutePlanner::route(const Eigen::Vector3d& from) const {
  validate();
  return planRoute(*field_, from, tolerance_);
}

std::vector<Route> RoutePlanner::routes(const std::vector<Eigen::Vector3d>& from) const {
  validate();
  std::vector<Route> out;
  out.reserve(from.size());
  for (const auto& p : from) out.push_back(planRoute(*field_, p, tolerance_));
  return out;
}

std::vector<Eigen::Vector3d> randomRouteSources(const DistanceFieldResult& f, std::size_t count, std::uint64_t seed) {
  std::vector<std::uint32_t> floors;
  for (std::uint32_t i = 0; i < f.distance.size(); ++i) {
    if (f.kind[i] == static_cast<std::uint8_t>(NavLabel::Floor) && std::isfinite(f.distance[i])) floors.push_back(i);
  }
  std::vector<Eigen::Vector3d> out;
  if (floors.empty()) return out;
  std::mt19937_64 rng(seed);
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t i = floors[static_cast<std::size_t>(rng() % floors.size())];
    out.push_back(standingPoint(f, f.space.voxel(i)));
  }
  return out;
}

std::vector<Eigen::Vector3d> RoutePlanner::randomSources(std::size_t count, std::uint64_t seed) const {
  validate();
  return randomRouteSources(*field_, count, seed);
}

RouteReliability routeReliability(const Route& route, const VoxelModel& carved) {
  RouteReliability r;
  r.voxels = route.voxels.size();
  for (const Eigen::Vector3i& v : route.voxels) {
    // Where the actor's feet are: the route voxel, or the one above it when it is the floor itself.
    // What lies below the feet is floor (observed hard, inferred, or solid never seen); what
    // matters is the space beside and above them.
    const std::uint8_t here = carved.get(v.x(), v.y(), v.z(), kUnknown);
    const Eigen::Vector3i s = isHard(here, ClassScheme::Carved) ? Eigen::Vector3i(v.x(), v.y(), v.z() + 1) : v;
    bool unknown = false;
    for (int dz = 0; dz <= 1 && !unknown; ++dz)
      for (int dy = -1; dy <= 1 && !unknown; ++dy)
        for (int dx = -1; dx <= 1 && !unknown; ++dx)
          unknown = carved.get(s.x() + dx, s.y() + dy, s.z() + dz, kUnknown) == kUnknown;
    r.borderUnknown += unknown ? 1 : 0;
    // The floor the feet stand on: the first voxel below them that is not empty (the layer above
    // a navigable floor holds no blocking voxel).
    int z = s.z() - 1;
    while (z >= 0 && !isBlocking(carved.get(s.x(), s.y(), z, kUnknown), ClassScheme::Carved)) --z;
    r.inferredFloor += z >= 0 && carved.get(s.x(), s.y(), z, kUnknown) == kInferredHard ? 1 : 0;
  }
  return r;
}

}  // namespace voxnav
