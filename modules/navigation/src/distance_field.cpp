/// \file distance_field.cpp
/// \brief Distances to the nearest exit through the navigable space, by Dijkstra over ColumnRuns.
///
/// The paper computes the chamfer distance transform with obstacles by repeating Borgefors' two
/// raster passes until nothing changes. Each pass relaxes every voxel from half of its neighbours,
/// so the fixpoint satisfies d(v) = min over neighbours u of d(u) + w(u, v) with d = 0 at the
/// destinations: it is the shortest-path distance in the neighbour graph of the source voxels.
/// Dijkstra computes that fixpoint directly. With integer weights 3/4/5 the keys of the queue
/// never differ by more than 5, so a ring of 6 buckets (Dial's algorithm) orders them in O(1):
/// the cost is O(navigable voxels * 26), independent of the grid's volume and of how many sweeps
/// the iteration would have needed (one per bend in the shortest paths, hundreds in a building).
/// The accurate metric uses real weights and a binary heap.
///
/// Ties between exits: keys are (distance, exit index) compared lexicographically, so a voxel
/// equidistant from two exits takes the lower index, independent of the traversal order.
/// Neighbours are found with ColumnRuns::find (1-3 runs per column); the voxel coordinates of the
/// space are kept in a side array (6 bytes per navigable voxel).

#include <voxnav/navigation/distance_field.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <queue>
#include <set>
#include <stdexcept>

namespace voxnav {

const char* distanceMetricName(DistanceMetric m) { return m == DistanceMetric::Chamfer345 ? "chamfer" : "accurate"; }

DistanceMetric parseDistanceMetric(const std::string& name) {
  if (name == "chamfer") return DistanceMetric::Chamfer345;
  if (name == "accurate") return DistanceMetric::Accurate;
  throw std::invalid_argument("unknown distance metric '" + name + "' (expected chamfer or accurate)");
}

namespace {

int gcd3(int a, int b, int c) { return std::gcd(std::gcd(std::abs(a), std::abs(b)), std::abs(c)); }

/// The voxels (other than the two ends) that the segment between the centres of voxel 0 and voxel
/// d passes through; where it runs exactly along a face or edge, both sides count.
std::vector<Eigen::Vector3i> crossedVoxels(const Eigen::Vector3i& d) {
  std::set<std::tuple<int, int, int>> cells;
  const int samples = 240;
  for (int s = 1; s < samples; ++s) {
    const Eigen::Vector3d p = d.cast<double>() * (static_cast<double>(s) / samples);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const double f = p[a] + 0.5;
      const double fl = std::floor(f);
      lo[a] = static_cast<int>(fl);
      hi[a] = std::abs(f - fl) < 1e-9 ? lo[a] - 1 : lo[a];  // on a boundary: both neighbours
      if (hi[a] < lo[a]) std::swap(hi[a], lo[a]);
    }
    for (int x = lo[0]; x <= hi[0]; ++x)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int z = lo[2]; z <= hi[2]; ++z) cells.insert({x, y, z});
  }
  std::vector<Eigen::Vector3i> out;
  for (auto [x, y, z] : cells) {
    const Eigen::Vector3i c(x, y, z);
    if (c != Eigen::Vector3i::Zero() && c != d) out.push_back(c);
  }
  return out;
}

MoveSet buildMoves(DistanceMetric metric) {
  MoveSet set;
  const int r = metric == DistanceMetric::Chamfer345 ? 1 : 2;
  for (int dz = -r; dz <= r; ++dz) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        if (gcd3(dx, dy, dz) != 1) continue;
        MoveSet::Move m;
        m.d = {dx, dy, dz};
        const int n = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (metric == DistanceMetric::Chamfer345) {
          m.chamferWeight = static_cast<std::uint32_t>(2 + n);  // 3, 4, 5
          m.weight = static_cast<float>(m.chamferWeight) / 3.0f;
        } else {
          m.chamferWeight = 0;
          m.weight = static_cast<float>(kAccurateScale * m.d.cast<double>().norm());
          if (m.d.cwiseAbs().maxCoeff() > 1) m.crossed = crossedVoxels(m.d);
        }
        set.moves.push_back(m);
      }
    }
  }
  return set;
}

struct Coord {
  std::uint16_t x, y, z;
};

std::vector<Coord> coordinates(const ColumnRuns& space) {
  std::vector<Coord> c(space.voxelCount());
  space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    for (int z = run.z0; z < run.z1; ++z) {
      c[run.first + static_cast<std::uint32_t>(z - run.z0)] = {static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                                                               static_cast<std::uint16_t>(z)};
    }
  });
  return c;
}

bool moveAllowed(const ColumnRuns& space, const Coord& c, const MoveSet::Move& m) {
  for (const auto& o : m.crossed) {
    if (!space.contains(c.x + o.x(), c.y + o.y(), c.z + o.z())) return false;
  }
  return true;
}

}  // namespace

const MoveSet& MoveSet::of(DistanceMetric metric) {
  static const MoveSet chamfer = buildMoves(DistanceMetric::Chamfer345);
  static const MoveSet accurate = buildMoves(DistanceMetric::Accurate);
  return metric == DistanceMetric::Chamfer345 ? chamfer : accurate;
}

namespace {

/// Snaps every exit to the nearest navigable floor voxel (centre distance) within `tolerance` (m):
/// their compact indices, and their voxels into `exitVoxels`. Throws std::invalid_argument naming
/// the exit when it is farther than the tolerance. O(exits * navigable voxels).
std::vector<std::uint32_t> snapExits(const NavigableSpaceResult& nav, const std::vector<Coord>& coord,
                                     const std::vector<ExitPoint>& exits, double tolerance, const std::string& who,
                                     std::vector<Eigen::Vector3i>& exitVoxels) {
  const GridGeometry& g = nav.geometry;
  const std::size_t n = coord.size();
  std::vector<std::uint32_t> exitIndex;
  for (std::size_t e = 0; e < exits.size(); ++e) {
    const Eigen::Vector3d& p = exits[e].position;
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t bestI = ColumnRuns::npos;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (nav.kind[i] != static_cast<std::uint8_t>(NavLabel::Floor)) continue;
      const double d = (g.center({coord[i].x, coord[i].y, coord[i].z}) - p).norm();
      if (d < best) {
        best = d;
        bestI = i;
      }
    }
    if (bestI == ColumnRuns::npos || best > tolerance) {
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "%s: exit %zu%s at (%.3f, %.3f, %.3f) is not within %.2f m of the navigable floor%s", who.c_str(), e,
                    exits[e].name.empty() ? "" : (" '" + exits[e].name + "'").c_str(), p.x(), p.y(), p.z(), tolerance,
                    bestI == ColumnRuns::npos ? " (there is no navigable floor)" : "");
      std::string msg = buf;
      if (bestI != ColumnRuns::npos) {
        const Eigen::Vector3d c = g.center({coord[bestI].x, coord[bestI].y, coord[bestI].z});
        std::snprintf(buf, sizeof buf, " (the nearest navigable floor voxel is %.2f m away, at (%.3f, %.3f, %.3f))", best,
                      c.x(), c.y(), c.z());
        msg += buf;
      }
      // A nearer floor voxel of a component that was not kept: keeping it would make the exit reachable.
      double rejectedBest = std::numeric_limits<double>::infinity();
      Eigen::Vector3d rejectedAt = Eigen::Vector3d::Zero();
      nav.rejected.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
        for (int z = run.z0; z < run.z1; ++z) {
          const std::uint32_t i = run.first + static_cast<std::uint32_t>(z - run.z0);
          if (nav.rejectedKind[i] != static_cast<std::uint8_t>(NavLabel::RejectedFloor)) continue;
          const Eigen::Vector3d c = g.center({x, y, z});
          const double d = (c - p).norm();
          if (d < rejectedBest) {
            rejectedBest = d;
            rejectedAt = c;
          }
        }
      });
      if (rejectedBest < best) {
        std::snprintf(buf, sizeof buf,
                      "; a floor component that was not kept lies %.2f m away, at (%.3f, %.3f, %.3f): keep the "
                      "components holding the exits (voxnav navigate --keep exits, the default) or all of them "
                      "(--keep all) to include it",
                      rejectedBest, rejectedAt.x(), rejectedAt.y(), rejectedAt.z());
        msg += buf;
      }
      throw std::invalid_argument(msg);
    }
    exitIndex.push_back(bestI);
    exitVoxels.emplace_back(coord[bestI].x, coord[bestI].y, coord[bestI].z);
  }
  return exitIndex;
}

/// Chamfer345 by Dial's algorithm: the exact integer distances into r.chamfer (units of
/// voxelSize / 3), metres into r.distance, the nearest exit into r.nearestExit (both sized n).
void chamferDistances(const ColumnRuns& space, const GridGeometry& g, const std::vector<Coord>& coord,
                      const std::vector<std::uint32_t>& exitIndex, DistanceFieldResult& r) {
  const std::size_t n = coord.size();
  constexpr std::uint32_t kInf = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t>& dist = r.chamfer;
  dist.assign(n, kInf);
  std::vector<std::uint16_t>& label = r.nearestExit;
  const int nx = g.dims.x(), ny = g.dims.y();
  const std::vector<ColumnRuns::Run>& runs = space.runs();
  // Dial's buckets: keys in the queue lie within [current, current + 5]. Entries carry their
  // voxel's coordinates, which saves a random access per pop.
  struct Entry {
    std::uint32_t i;
    Coord c;
  };
  std::vector<Entry> bucket[6];
  for (std::size_t e = 0; e < exitIndex.size(); ++e) {
    const std::uint32_t i = exitIndex[e];
    if (dist[i] == 0 && label[i] <= e) continue;  // two exits on one voxel: the lower index
    dist[i] = 0;
    label[i] = static_cast<std::uint16_t>(e);
    bucket[0].push_back({i, coord[i]});
  }
  std::size_t pending = bucket[0].size();
  for (std::uint32_t key = 0; pending > 0; ++key) {
    std::vector<Entry>& b = bucket[key % 6];
    for (std::size_t k = 0; k < b.size(); ++k) {
      const std::uint32_t i = b[k].i;
      --pending;
      if (dist[i] != key) continue;  // stale entry
      const Coord c = b[k].c;
      const std::uint16_t li = label[i];
      // The 26 neighbours, column by column: 9 column lookups instead of 26 finds.
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = c.y + dy;
        if (y < 0 || y >= ny) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c.x + dx;
          if (x < 0 || x >= nx) continue;
          const std::uint32_t horizontal = static_cast<std::uint32_t>((dx != 0) + (dy != 0));
          const int zlo = c.z - 1, zhi = c.z + 1;
          for (std::uint32_t q = space.columnBegin(x, y), qe = space.columnEnd(x, y); q < qe; ++q) {
            const ColumnRuns::Run& run = runs[q];
            if (run.z1 <= zlo) continue;
            if (run.z0 > zhi) break;
            for (int z = std::max(zlo, run.z0), zEnd = std::min(zhi, run.z1 - 1); z <= zEnd; ++z) {
              const std::uint32_t steps = horizontal + (z != c.z ? 1u : 0u);
              if (steps == 0) continue;  // the voxel itself
              const std::uint32_t j = run.first + static_cast<std::uint32_t>(z - run.z0);
              const std::uint32_t nd = key + 2 + steps;  // 3 face, 4 edge, 5 corner
              if (nd < dist[j] || (nd == dist[j] && li < label[j])) {
                dist[j] = nd;
                label[j] = li;
                bucket[nd % 6].push_back({j, Coord{static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                                                   static_cast<std::uint16_t>(z)}});
                ++pending;
              }
            }
          }
        }
      }
    }
    b.clear();
  }
  const float unit = static_cast<float>(g.voxelSize / 3.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (dist[i] != kInf) r.distance[i] = static_cast<float>(dist[i]) * unit;
  }
}

/// The accurate metric by Dijkstra with a binary heap: metres into r.distance, the nearest exit
/// into r.nearestExit (both sized n).
void accurateDistances(const ColumnRuns& space, const GridGeometry& g, const std::vector<Coord>& coord,
                       const std::vector<std::uint32_t>& exitIndex, DistanceFieldResult& r) {
  const std::size_t n = coord.size();
  const MoveSet& moves = MoveSet::of(DistanceMetric::Accurate);
  using Entry = std::pair<std::pair<double, std::uint16_t>, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<std::uint16_t>& label = r.nearestExit;
  for (std::size_t e = 0; e < exitIndex.size(); ++e) {
    const std::uint32_t i = exitIndex[e];
    if (dist[i] == 0.0 && label[i] <= e) continue;
    dist[i] = 0.0;
    label[i] = static_cast<std::uint16_t>(e);
    heap.push({{0.0, static_cast<std::uint16_t>(e)}, i});
  }
  while (!heap.empty()) {
    const auto [key, i] = heap.top();
    heap.pop();
    if (key.first != dist[i] || key.second != label[i]) continue;
    const Coord c = coord[i];
    for (const auto& m : moves.moves) {
      const std::uint32_t j = space.find(c.x + m.d.x(), c.y + m.d.y(), c.z + m.d.z());
      if (j == ColumnRuns::npos) continue;
      const double nd = key.first + m.weight;
      if (nd < dist[j] || (nd == dist[j] && key.second < label[j])) {
        if (!moveAllowed(space, c, m)) continue;
        dist[j] = nd;
        label[j] = key.second;
        heap.push({{nd, key.second}, j});
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(dist[i])) r.distance[i] = static_cast<float>(dist[i] * g.voxelSize);
  }
}

/// The algorithm (see the file comment). Arguments checked by the callers; messages start with `who`.
void distanceField(const NavigableSpaceResult& nav, const std::vector<ExitPoint>& exits, DistanceMetric metric,
                   double tolerance, const std::string& who, DistanceFieldResult& result) {
  const auto start = std::chrono::steady_clock::now();
  const ColumnRuns& space = nav.space;
  const GridGeometry& g = nav.geometry;

  DistanceFieldResult r;
  r.geometry = g;
  r.metric = metric;
  r.space = space;
  r.kind = nav.kind;
  r.exits = exits;
  const std::size_t n = space.voxelCount();
  const std::vector<Coord> coord = coordinates(space);
  const std::vector<std::uint32_t> exitIndex = snapExits(nav, coord, exits, tolerance, who, r.exitVoxels);

  r.distance.assign(n, std::numeric_limits<float>::infinity());
  r.nearestExit.assign(n, kNoExit);
  if (metric == DistanceMetric::Chamfer345) chamferDistances(space, g, coord, exitIndex, r);
  else accurateDistances(space, g, coord, exitIndex, r);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(r.distance[i])) {
      ++r.reachable;
      r.maxDistance = std::max(r.maxDistance, r.distance[i]);
    } else {
      ++r.unreachable;
    }
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result = std::move(r);
}

/// The checks both entry points make; messages start with `who`.
void checkArguments(const std::vector<ExitPoint>& exits, DistanceMetric metric, double tolerance, const GridGeometry& g,
                    const std::string& who) {
  auto bad = [&who](const std::string& name, const std::string& why) {
    throw std::invalid_argument(who + ": parameter '" + name + "' " + why);
  };
  if (exits.size() >= kNoExit) {
    bad("exits", "holds " + std::to_string(exits.size()) + " exits, at most " + std::to_string(kNoExit - 1) + " are supported");
  }
  for (std::size_t e = 0; e < exits.size(); ++e) {
    if (!exits[e].position.allFinite()) bad("exits", "exit " + std::to_string(e) + " is not a finite point");
  }
  if (!(tolerance >= 0.0)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", tolerance);
    bad("snapTolerance", std::string("must be >= 0 m, got ") + buf);
  }
  if (metric != DistanceMetric::Chamfer345 && metric != DistanceMetric::Accurate) {
    bad("metric", "is not Chamfer345 or Accurate");
  }
  if (g.dims.maxCoeff() > 65535) {
    throw std::invalid_argument(who + ": grids above 65535 voxels per axis are not supported, got " + g.describe());
  }
}

}  // namespace

void computeDistanceField(const NavigableSpaceResult& space, const std::vector<ExitPoint>& exits, DistanceMetric metric,
                          double snapTolerance, DistanceFieldResult& result) {
  const std::string who = "computeDistanceField";
  if (exits.empty()) throw std::invalid_argument(who + ": no exits");
  checkArguments(exits, metric, snapTolerance, space.geometry, who);
  distanceField(space, exits, metric, snapTolerance, who, result);
}

void DistanceField::validate() const {
  if (!space_) fail("no input space; call setInputSpace() first");
  if (exits_.empty()) fail("no exits; call addExit() first");
  checkArguments(exits_, metric_, tolerance_, space_->geometry, className());
}

void DistanceField::compute(DistanceFieldResult& result) {
  validate();
  distanceField(*space_, exits_, metric_, tolerance_, className(), result);
}

DenseGrid<float> DistanceFieldResult::denseDistance(float unreached) const {
  DenseGrid<float> out(geometry, unreached);
  space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    for (int z = run.z0; z < run.z1; ++z) {
      const float d = distance[run.first + static_cast<std::uint32_t>(z - run.z0)];
      out.at(x, y, z) = std::isfinite(d) ? d : unreached;
    }
  });
  return out;
}

DenseGrid<std::uint16_t> DistanceFieldResult::denseNearestExit() const {
  DenseGrid<std::uint16_t> out(geometry, 0);
  space.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    for (int z = run.z0; z < run.z1; ++z) {
      const std::uint16_t e = nearestExit[run.first + static_cast<std::uint32_t>(z - run.z0)];
      out.at(x, y, z) = e == kNoExit ? 0 : static_cast<std::uint16_t>(e + 1);
    }
  });
  return out;
}

void DistanceFieldResult::forEachDistanceSlice(const std::function<void(int z, const std::vector<float>& slice)>& f) const {
  const int nx = geometry.dims.x(), ny = geometry.dims.y(), nz = geometry.dims.z();
  std::vector<float> slice(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int z = 0; z < nz; ++z) {
    std::fill(slice.begin(), slice.end(), std::numeric_limits<float>::infinity());
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const std::uint32_t i = space.find(x, y, z);
        if (i != ColumnRuns::npos) slice[static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(y)] = distance[i];
      }
    }
    f(z, slice);
  }
}

}  // namespace voxnav
