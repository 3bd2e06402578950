// EvidenceCompletion: the station prior, air and floor inference from sparse sampling
// (evidence_completion.h has the what and why; this file the how).
//
// Everything works in voxel units: u = (p - origin) / size, so a voxel (x, y, z) spans
// [x, x + 1) and its centre is x + 0.5. Columns are (x, y); a floor voxel's top is z + 1.
//
// The station prior, per station, reads only the observed model B:
//  1. Around the station, every column within a search radius is walked down from the scanner's
//     height through transparent voxels; the first other voxel, when hard, is the column's seen
//     surface. Those at the cone's edge (horizontal distance within [-1, w] voxels of the cone
//     radius at their depth, w = max(3 voxels, 0.15 m)) vote for the floor height; the most
//     voted height wins if at least a quarter of the ring's circumference (and 4 columns) voted.
//  2. The ring [r, r + w] at that floor, by azimuth sector: floor columns; openings (the walk goes
//     below the floor); obstacles (it stops on something higher than a voxel above the floor).
//     One convex hull per run of neighbouring sectors holding openings or obstacles.
//  3. Every column of the cone's footprint (distance <= r + 0.5) whose sector and both neighbours
//     show only floor and which lies more than a voxel from every hull: the voxel just above the
//     cone's part of the column must be transparent (else something stands in it, seen above the
//     cone: left alone); the column is walked down from there to the floor, unknown -> inferred
//     transparent, until a hard voxel (then nothing in the column: how far the solid under it
//     reaches up is not known) or the floor voxel, which becomes inferred hard when unknown.
// The stations' changes are merged by maximum (inferred hard over inferred transparent), on
// unknown voxels only.
//
// Air inference reads B + priors: the unknown voxels within two 6-neighbour steps of air, each
// tested against every station's BeamMap (3 x 3 cells around its direction: every beam there went
// a voxel farther, and the four quadrants each hold one).
//
// Floor inference reads B' = B + priors + air. Floor voxels F: hard (observed or inferred) under
// air (transparent or inferred transparent). Candidates: unknown voxels at a height holding F,
// whose first non-unknown voxel above (within 8) is air. For each candidate and station (in any
// order: acceptance is a property of the pair), with h the scanner's height above the candidate's
// top and d the horizontal distance: along the radial direction the columns at the candidate's
// height are stepped through in half-voxel steps, both ways, until the walk's column or one within
// half the azimuth spacing across it is floor within two voxel layers (a sloping or noisy floor),
// or the walk's column is neither a candidate nor floor (an opening: no floor). The gap between the
// two ends is accepted when the candidate's height lies between theirs (or one below both) and the
// gap is no longer than the predicted spacing at the far end, plus the shadow of a step down, plus
// the margin; and when the segment from the scanner to a point above the candidate (lifted over the
// layer grazing beams leave unknown) crosses no hard voxel and is at most half unknown. The
// decisions are collected per chunk and applied afterwards, so threads never race.

#include <voxnav/carving/evidence_completion.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include <voxnav/carving/three_class_carver.h>
#include <voxnav/core/fast_math.h>
#include <voxnav/core/memory.h>
#include <voxnav/core/parallel.h>

#include "beam_walk.h"
#include "direction_bins.h"

namespace voxnav {
namespace {


bool isAir(std::uint8_t v) { return v == kTransparent || v == kInferredTransparent; }
bool isSolid(std::uint8_t v) { return v == kCarvedHard || v == kInferredHard; }

struct Grid {
  const GridGeometry& g;
  const std::vector<std::uint8_t>& v;
  int nx, ny, nz;
  Grid(const GridGeometry& geometry, const std::vector<std::uint8_t>& values)
      : g(geometry), v(values), nx(geometry.dims.x()), ny(geometry.dims.y()), nz(geometry.dims.z()) {}
  [[nodiscard]] std::size_t index(int x, int y, int z) const { return g.index(x, y, z); }
  [[nodiscard]] std::uint8_t at(int x, int y, int z) const {
    return g.contains(x, y, z) ? v[g.index(x, y, z)] : kUnknown;
  }
  [[nodiscard]] bool floorAt(int x, int y, int z) const { return isSolid(at(x, y, z)) && isAir(at(x, y, z + 1)); }
};

struct Point2 {
  double x, y;
};

double cross(const Point2& o, const Point2& a, const Point2& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

/// Andrew's monotone chain: the convex hull, counter-clockwise, without repeated points.
std::vector<Point2> convexHull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end(), [](const Point2& a, const Point2& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  p.erase(std::unique(p.begin(), p.end(), [](const Point2& a, const Point2& b) { return a.x == b.x && a.y == b.y; }), p.end());
  if (p.size() < 3) return p;
  std::vector<Point2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

double segmentDistance(const Point2& q, const Point2& a, const Point2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((q.x - a.x) * dx + (q.y - a.y) * dy) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(q.x - a.x - t * dx, q.y - a.y - t * dy);
}

/// Distance from q to the convex polygon (0 inside); a polygon of 1 or 2 points is a point or segment.
double hullDistance(const Point2& q, const std::vector<Point2>& hull) {
  if (hull.empty()) return std::numeric_limits<double>::infinity();
  if (hull.size() == 1) return std::hypot(q.x - hull[0].x, q.y - hull[0].y);
  bool inside = hull.size() >= 3;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Point2& a = hull[i];
    const Point2& b = hull[(i + 1) % hull.size()];
    best = std::min(best, segmentDistance(q, a, b));
    if (hull.size() >= 3 && cross(a, b, q) < 0) inside = false;
  }
  return inside ? 0.0 : best;
}

/// One station's prior on the observed model `B`: the voxels it makes inferred, as (index, value).
StationPrior stationPrior(const Grid& B, const EvidenceStation& st, std::vector<std::pair<std::size_t, std::uint8_t>>& changes) {
  StationPrior r;
  r.name = st.name;
  r.sampling = st.sampling;
  const GridGeometry& g = B.g;
  const double s = g.voxelSize;
  const Eigen::Vector3d p = (st.pose.position - g.origin) / s;
  const int cx = static_cast<int>(std::floor(p.x())), cy = static_cast<int>(std::floor(p.y()));
  const int sz = static_cast<int>(std::floor(p.z()));
  if (cx < 0 || cy < 0 || cx >= B.nx || cy >= B.ny || sz < 1) {
    r.why = "the station lies outside the grid";
    return r;
  }
  const double cone = st.sampling.blindConeDeg() * kPi / 180.0;
  if (cone >= 80.0 * kPi / 180.0) {
    r.why = "the blind cone is implausibly wide (" + std::to_string(st.sampling.blindConeDeg()) + " deg)";
    return r;
  }
  const double tanCone = std::tan(cone);
  const int top = std::min(sz, B.nz - 1);
  const double w = std::max(3.0, std::ceil(0.15 / s));
  const double searchR = std::min(static_cast<double>(top + 1) * tanCone + w, 4.0 / s + w);
  const int R = static_cast<int>(std::ceil(searchR));

  // The first seen surface below the scanner per column: z of the hard voxel under transparent
  // ones, or -1; `below`: the walk passed the given height in transparent voxels.
  auto walkDown = [&](int x, int y, int& surface) {
    int z = top;
    while (z >= 0 && B.at(x, y, z) == kTransparent) --z;
    surface = (z >= 0 && z < top && B.at(x, y, z) == kCarvedHard) ? z : -1;
    return z;  // the first non-transparent voxel (or -1)
  };
  auto distance = [&](int x, int y) { return std::hypot(x + 0.5 - p.x(), y + 0.5 - p.y()); };

  // 1. The floor height voted by the columns at the cone's edge.
  std::map<int, int> votes;
  for (int y = std::max(0, cy - R); y <= std::min(B.ny - 1, cy + R); ++y) {
    for (int x = std::max(0, cx - R); x <= std::min(B.nx - 1, cx + R); ++x) {
      const double rho = distance(x, y);
      if (rho > searchR) continue;
      int surface;
      walkDown(x, y, surface);
      if (surface < 0) continue;
      const double edge = (p.z() - (surface + 1)) * tanCone;
      if (p.z() - (surface + 1) < 1.0) continue;  // not below the scanner
      if (rho >= edge - 1.0 && rho <= edge + w) ++votes[surface];
    }
  }
  int floorZ = -1, best = 0;
  for (const auto& [z, n] : votes) {
    if (n > best || (n == best && z > floorZ)) best = n, floorZ = z;
  }
  if (floorZ < 0) {
    r.why = "no floor observed around the blind cone";
    return r;
  }
  const double h = p.z() - (floorZ + 1);
  const double coneR = h * tanCone;
  const double needed = std::max(4.0, 0.25 * 2.0 * kPi * std::max(coneR, 1.0));
  if (best < needed) {
    r.why = "too little floor observed around the blind cone (" + std::to_string(best) + " columns)";
    return r;
  }
  r.floorZ = g.origin.z() + (floorZ + 1) * s;
  r.coneRadius = coneR * s;

  // 2. The ring around the cone, by azimuth sector: floor, openings (the walk went below the
  //    floor: a stairwell, a step down) and obstacles (it stopped on something hard above the floor:
  //    a wall, a table reaching into the cone).
  std::vector<Point2> openings, obstacles;
  const int RR = static_cast<int>(std::ceil(coneR + w));
  const int sectors = std::clamp(static_cast<int>(std::lround(2.0 * kPi * std::max(coneR, 1.0) / 1.5)), 8, 64);
  std::vector<int> sectorFloor(static_cast<std::size_t>(sectors), 0), sectorOther(static_cast<std::size_t>(sectors), 0);
  auto sectorOf = [&](int x, int y) {
    const double a = std::atan2(y + 0.5 - p.y(), x + 0.5 - p.x());
    return static_cast<int>(std::floor((a + kPi) / (2.0 * kPi) * sectors)) % sectors;
  };
  for (int y = std::max(0, cy - RR); y <= std::min(B.ny - 1, cy + RR); ++y) {
    for (int x = std::max(0, cx - RR); x <= std::min(B.nx - 1, cx + RR); ++x) {
      const double rho = distance(x, y);
      if (rho < coneR || rho > coneR + w) continue;
      int surface;
      const int stop = walkDown(x, y, surface);
      const std::size_t k = static_cast<std::size_t>(sectorOf(x, y));
      if (surface >= floorZ - 1 && surface <= floorZ + 1) {
        ++sectorFloor[k];
      } else {
        ++sectorOther[k];
        if (stop < floorZ - 1 || (stop < floorZ && surface < 0)) openings.push_back({x + 0.5, y + 0.5});
        else if (surface > floorZ + 1) obstacles.push_back({x + 0.5, y + 0.5});
      }
    }
  }
  r.openings = openings.size();
  // One hull per run of neighbouring sectors: a wall on each side of a corridor is two
  // obstacles, not one hull across the corridor.
  std::vector<std::vector<Point2>> hulls;
  for (const std::vector<Point2>* set : {&openings, &obstacles}) {
    std::vector<std::vector<Point2>> bySector(static_cast<std::size_t>(sectors));
    for (const Point2& q : *set) {
      bySector[static_cast<std::size_t>(sectorOf(static_cast<int>(std::floor(q.x)), static_cast<int>(std::floor(q.y))))].push_back(q);
    }
    int start = 0;  // a sector without points, so that runs do not wrap around it
    while (start < sectors && !bySector[static_cast<std::size_t>(start)].empty()) ++start;
    std::vector<Point2> run;
    for (int k = 0; k <= sectors; ++k) {
      const std::vector<Point2>& here = bySector[static_cast<std::size_t>((start + k) % sectors)];
      if (!here.empty() && k < sectors) {
        run.insert(run.end(), here.begin(), here.end());
      } else if (!run.empty()) {
        hulls.push_back(convexHull(run));
        run.clear();
      }
    }
    if (start == sectors && !set->empty()) hulls.push_back(convexHull(*set));  // every sector: one hull
  }
  auto sectorClear = [&](int k) {
    const std::size_t i = static_cast<std::size_t>((k + sectors) % sectors);
    return sectorFloor[i] > 0 && sectorOther[i] == 0;
  };

  // 3. The cone's footprint.
  for (int y = std::max(0, cy - RR); y <= std::min(B.ny - 1, cy + RR); ++y) {
    for (int x = std::max(0, cx - RR); x <= std::min(B.nx - 1, cx + RR); ++x) {
      const double rho = distance(x, y);
      const bool own = x == cx && y == cy;
      if (!own && rho > coneR + 0.5) continue;
      // Completed only where the ring beyond shows floor and nothing else (this sector and its
      // neighbours), and away from the openings and obstacles seen on the ring.
      if (!own) {
        const int k = sectorOf(x, y);
        if (rho >= 1.0 && !(sectorClear(k - 1) && sectorClear(k) && sectorClear(k + 1))) continue;
        const Point2 q{x + 0.5, y + 0.5};
        bool nearHull = false;
        for (const std::vector<Point2>& hull : hulls) nearHull = nearHull || hullDistance(q, hull) <= 1.0;
        if (nearHull) continue;
      }
      // The highest voxel of the column inside the cone (its centre at least rho / tan below the scanner).
      int zTop = tanCone > 1e-3 ? static_cast<int>(std::floor(p.z() - rho / tanCone - 0.5)) : floorZ;
      if (own) zTop = std::max(zTop, top);
      zTop = std::min(zTop, top);
      if (zTop <= floorZ) {
        // The cone is thinner than a voxel here: only the floor, when the column above it is seen.
        if (!isAir(B.at(x, y, floorZ + 1))) continue;
      } else if (!own && zTop + 1 <= top && B.at(x, y, zTop + 1) != kTransparent) {
        continue;  // the column above the cone is not seen as empty: something may stand in it
      }
      bool blocked = false;
      std::size_t air = 0;
      std::vector<std::pair<std::size_t, std::uint8_t>> column;
      for (int z = zTop; z > floorZ; --z) {
        const std::uint8_t v = B.at(x, y, z);
        if (v == kUnknown) {
          column.emplace_back(B.index(x, y, z), kInferredTransparent);
          ++air;
        } else if (v != kTransparent) {
          blocked = true;
          break;
        }
      }
      // A hard voxel above the floor: the premise (air down to the floor) fails in this column, and
      // how far the solid under that surface reaches up into the unknown is not known (a stair's
      // tread whose top no beam hit, walked down to its observed underside): nothing is inferred.
      if (blocked) {
        column.clear();
        air = 0;
      }
      const std::uint8_t f = B.at(x, y, floorZ);
      if (!blocked && f == kUnknown) {
        column.emplace_back(B.index(x, y, floorZ), kInferredHard);
        ++r.floor;
      }
      r.air += air;
      changes.insert(changes.end(), column.begin(), column.end());
    }
  }
  r.applied = true;
  return r;
}

/// A floor inference candidate: an unknown voxel at floor height under carved air.
struct Candidate {
  int x, y, z;
  int above;  ///< unknown voxels between it and the air above
};

/// The station sees the place: the segment from the scanner crosses no hard voxel (a wall seen
/// from either side has a hard face), and no more than half of it is unknown (the air between
/// beams far from a scanner is a sieve of unknown voxels; a segment mostly through unknown space
/// goes where the station did not look).
bool segmentThroughAir(const Grid& B, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const std::vector<Eigen::Vector3i> cells = segmentVoxels(B.g, B.g.origin + from * B.g.voxelSize, B.g.origin + to * B.g.voxelSize);
  std::size_t unknown = 0;
  for (std::size_t i = 0; i + 1 < cells.size(); ++i) {
    const std::uint8_t v = B.at(cells[i].x(), cells[i].y(), cells[i].z());
    if (isSolid(v)) return false;
    unknown += v == kUnknown ? 1 : 0;
  }
  return 2 * unknown <= cells.size();
}

}  // namespace

BeamMap beamMapOf(const ScanCloud& scan, const ScanSampling& sampling, int threads, const VoxelModel* surfaces) {
  BeamMap m;
  if (!sampling.known()) return m;
  m.elevationStepDeg = sampling.elevationStepDeg;
  m.azimuthStepDeg = sampling.azimuthStepDeg;
  m.rows = static_cast<int>(std::ceil(180.0 / m.elevationStepDeg)) + 1;
  m.columns = static_cast<int>(std::ceil(360.0 / m.azimuthStepDeg));
  resizeOnHugePages(m.range, static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.columns),
                    std::numeric_limits<float>::quiet_NaN());
  const Eigen::Quaterniond toScanner = scan.pose.orientation.normalized().conjugate();
  // A beam's cell: the nearest row and column to its elevation (asin) and azimuth (atan2). Found
  // with fastAtan2 first, and with asin and atan2 only when that lands within fastAtan2's error of
  // a cell boundary (a few beams in a hundred at 0.1 degrees): the same cells, at a quarter of the
  // time of two libm calls and two roundings per beam.
  const double elMargin = (kFastAtan2Error + 1e-12) * 180.0 / kPi / m.elevationStepDeg;
  const double azMargin = (kFastAtan2Error + 1e-12) * 180.0 / kPi / m.azimuthStepDeg;
  auto cellOf = [](double u, double margin, auto exact) {
    const double f = std::floor(u);
    if (std::abs(u - f - 0.5) > margin) return static_cast<long>(f) + (u - f > 0.5 ? 1 : 0);
    return std::lround(exact());
  };
  // Before both: the cell by sign tests from the cells of the thread's last beams (DirectionBins,
  // which leaves every beam within 1e-9 of a boundary to the rule above).
  const detail::DirectionBins cells(m.elevationStepDeg * kPi / 180.0, m.rows, m.azimuthStepDeg * kPi / 180.0, m.columns);
  // The rules above, for the beams the sign tests leave (out of line: a few in a hundred).
  // `d`: the beam's direction, of length `len` > 0.
  auto exactCell = [&](const Eigen::Vector3d& d, double len, int& r, int& c) __attribute__((noinline)) {
    const Eigen::Vector3d dir = d / len;
    const double horizontal = std::sqrt(dir.x() * dir.x() + dir.y() * dir.y());
    const double elFast = fastAtan2(dir.z(), horizontal) * 180.0 / kPi, azFast = fastAtan2(dir.y(), dir.x()) * 180.0 / kPi;
    const long row = cellOf((elFast + 90.0) / m.elevationStepDeg, elMargin, [&] {
      return (std::asin(std::clamp(dir.z(), -1.0, 1.0)) * 180.0 / kPi + 90.0) / m.elevationStepDeg;
    });
    const long col = cellOf((azFast + 180.0) / m.azimuthStepDeg, azMargin, [&] {
      return (std::atan2(dir.y(), dir.x()) * 180.0 / kPi + 180.0) / m.azimuthStepDeg;
    });
    r = static_cast<int>(std::clamp<long>(row, 0, m.rows - 1));
    c = static_cast<int>(col % m.columns);
  };
  // The shortest range per cell into `map` (NaN: empty; NaN compares false, so an empty cell takes
  // the range).
  auto put = [&](float* map, const Eigen::Vector3d& d, double len, float range, detail::BinGuess& guess)
                 __attribute__((always_inline)) {
    int r, c;
    guess.next(m.columns, r, c);
    if (!cells.find(d.data(), std::sqrt(d.x() * d.x() + d.y() * d.y()), len, r, c)) exactCell(d, len, r, c);
    guess.took(r, c, m.columns);
    float& cell = map[static_cast<std::size_t>(r) * static_cast<std::size_t>(m.columns) + static_cast<std::size_t>(c)];
    if (!(cell <= range)) cell = range;
  };
  // With `surfaces`: the centre of the first hard voxel after the scanner's that the beam meets
  // before its end (the walk carveScan makes with BeamExtent::ToFirstSurface), else NaN.
  std::optional<detail::WalkGrid> walkGrid;
  double origin[3] = {0.0, 0.0, 0.0};
  if (surfaces) {
    walkGrid.emplace(surfaces->geometry());
    detail::toVoxelUnits(surfaces->geometry(), scan.pose.position, origin);
  }
  auto stoppedAt = [&](const Eigen::Vector3f& p) {
    double b[3];
    detail::toVoxelUnits(surfaces->geometry(), p.cast<double>(), b);
    detail::nudgeIntoSurface(origin, b);
    const std::uint8_t* data = surfaces->data();
    std::size_t stop = 0;
    bool stopped = false, endInside = false;
    detail::walkSegmentUntil(
        *walkGrid, origin, b,
        [&](std::size_t idx, bool first) {
          if (!detail::endsBeam(data, idx, first)) return true;
          stop = idx;
          return false;
        },
        [](std::size_t, bool) {}, stopped, endInside);
    if (!stopped) return std::numeric_limits<double>::quiet_NaN();
    return (surfaces->geometry().center(surfaces->geometry().coords(stop)) - scan.pose.position).norm();
  };
  // The beams (returns, then misses) in one contiguous part per thread, each part binned into a
  // map of its own and the maps merged by a minimum per cell: the same map for any thread count,
  // without an atomic compare-and-swap per beam (which was a third of the binning's time).
  const std::size_t np = scan.points.size(), n = np + scan.misses.size();
  const std::size_t parts = std::min<std::size_t>(static_cast<std::size_t>(std::clamp(detail::resolveThreads(threads), 1, 4)),
                                                  std::max<std::size_t>(1, n / (1 << 16)));
  const std::size_t part = std::max<std::size_t>(1, (n + parts - 1) / parts);
  std::vector<std::vector<float>> partMaps(parts - 1);
  for (std::vector<float>& pm : partMaps) resizeOnHugePages(pm, m.range.size(), std::numeric_limits<float>::quiet_NaN());
  detail::parallelChunks(n, part, threads, [&](std::size_t begin, std::size_t end) {
    float* map = begin == 0 ? m.range.data() : partMaps[begin / part - 1].data();
    detail::BinGuess guess;
    for (std::size_t i = begin; i < end; ++i) {
      if (i >= np) {
        const Eigen::Vector3d d = toScanner * scan.misses[i - np].cast<double>();
        const double len = d.norm();
        if (len > 0.0) put(map, d, len, std::numeric_limits<float>::infinity(), guess);
        continue;
      }
      const Eigen::Vector3d d = toScanner * (scan.points[i].cast<double>() - scan.pose.position);
      const double len = d.norm();
      if (!(len > 0.0)) continue;
      double range = len;
      if (surfaces) {
        const double stop = stoppedAt(scan.points[i]);
        if (stop < len) range = stop;  // NaN compares false: not stopped
      }
      put(map, d, len, static_cast<float>(range), guess);
    }
  });
  if (!partMaps.empty()) {
    detail::parallelChunks(m.range.size(), 1 << 16, threads, [&](std::size_t begin, std::size_t end) {
      for (const std::vector<float>& pm : partMaps) {
        for (std::size_t c = begin; c < end; ++c) {
          if (!(m.range[c] <= pm[c]) && !std::isnan(pm[c])) m.range[c] = pm[c];
        }
      }
    });
  }
  return m;
}

EvidenceStation evidenceStation(const ScanCloud& scan, bool withBeams, int threads, const VoxelModel* surfaces) {
  EvidenceStation st{scan.name, scan.pose, samplingOrEstimate(scan), scan.maxRange, nullptr};
  if (withBeams && st.sampling.known()) {
    st.beams = std::make_shared<const BeamMap>(beamMapOf(scan, st.sampling, threads, surfaces));
  }
  return st;
}

std::vector<EvidenceStation> evidenceStations(const std::vector<ScanCloud>& scans) {
  std::vector<EvidenceStation> out;
  out.reserve(scans.size());
  for (const ScanCloud& s : scans) out.push_back(evidenceStation(s));
  return out;
}

void EvidenceCompletion::validate() const {
  validateInput();
  if (classScheme() != ClassScheme::Carved) badParameter("input", "must be a carved model (unknown/transparent/hard)");
  if (!(margin_ >= 0.0) || !std::isfinite(margin_)) badParameter("margin", "must be >= 0 voxels and finite, got " + number(margin_));
  if (!(maxStepDown_ >= 0.0) || !std::isfinite(maxStepDown_)) {
    badParameter("maxStepDown", "must be >= 0 m and finite, got " + number(maxStepDown_));
  }
  if (threads_ < 0) badParameter("threads", "must be >= 0 (0: all cores), got " + std::to_string(threads_));
  for (const EvidenceStation& st : stations_) {
    if (!st.pose.position.allFinite()) badParameter("stations", "station '" + st.name + "' has no finite position");
  }
}

void EvidenceCompletion::compute(CompletedModel& out) {
  validate();
  const auto start = std::chrono::steady_clock::now();
  const VoxelModel& input = resolveInput();
  const GridGeometry& g = input.geometry();
  CompletedModel result;
  result.model = VoxelModel(g, kUnknown);
  std::vector<std::uint8_t>& v = result.model.values();
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = observedOnly(input[i]);

  // The station prior: every station on the observed model, merged by maximum.
  if (prior_) {
    const std::vector<std::uint8_t> observed = v;
    const Grid B(g, observed);
    for (const EvidenceStation& st : stations_) {
      std::vector<std::pair<std::size_t, std::uint8_t>> changes;
      result.stats.stations.push_back(stationPrior(B, st, changes));
      for (const auto& [i, value] : changes) v[i] = std::max(v[i], value);
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      result.stats.priorAir += v[i] == kInferredTransparent ? 1 : 0;
      result.stats.priorFloor += v[i] == kInferredHard ? 1 : 0;
    }
  }

  // Air inference: unknown voxels near carved air that lie inside a station's beam fan.
  if (air_) {
    const std::vector<std::uint8_t> base = v;
    const Grid B(g, base);
    const int nx = B.nx, ny = B.ny, nz = B.nz;
    // Within two voxels (6-neighbour steps) of air.
    std::vector<std::uint8_t> near(base.size(), 0);
    for (std::size_t i = 0; i < base.size(); ++i) near[i] = isAir(base[i]) ? 2 : 0;
    for (int pass = 0; pass < 2; ++pass) {
      const std::vector<std::uint8_t> prev = near;
      const std::uint8_t mark = pass == 0 ? 1 : 3;
      for (int z = 0; z < nz; ++z)
        for (int y = 0; y < ny; ++y)
          for (int x = 0; x < nx; ++x) {
            const std::size_t i = g.index(x, y, z);
            if (prev[i] || base[i] != kUnknown) continue;
            const bool n = (x > 0 && prev[i - 1]) || (x + 1 < nx && prev[i + 1]) ||
                           (y > 0 && prev[i - static_cast<std::size_t>(nx)]) || (y + 1 < ny && prev[i + static_cast<std::size_t>(nx)]) ||
                           (z > 0 && prev[i - static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny)]) ||
                           (z + 1 < nz && prev[i + static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny)]);
            if (n) near[i] = mark;
          }
    }
    std::vector<std::size_t> airCands;
    for (std::size_t i = 0; i < base.size(); ++i) {
      if (base[i] == kUnknown && near[i]) airCands.push_back(i);
    }
    near.clear();
    near.shrink_to_fit();
    result.stats.airCandidates = airCands.size();
    struct Fan {
      Eigen::Vector3d position;
      Eigen::Matrix3d toScanner;
      const BeamMap* map;
    };
    std::vector<Fan> fans;
    for (const EvidenceStation& st : stations_) {
      if (st.beams && !st.beams->empty()) {
        fans.push_back({st.pose.position, st.pose.orientation.normalized().conjugate().toRotationMatrix(), st.beams.get()});
      }
    }
    const double margin = g.voxelSize;
    std::vector<std::uint8_t> inFan(airCands.size(), 0);
    detail::parallelChunks(airCands.size(), 8192, threads_, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        const Eigen::Vector3i c = g.coords(airCands[k]);
        const Eigen::Vector3d centre = g.center(c);
        for (const Fan& f : fans) {
          const Eigen::Vector3d d = f.toScanner * (centre - f.position);
          const double r = d.norm();
          if (!(r > 0.0)) continue;
          const BeamMap& m = *f.map;
          const double el = std::asin(std::clamp(d.z() / r, -1.0, 1.0)) * 180.0 / kPi, az = std::atan2(d.y(), d.x()) * 180.0 / kPi;
          const double fr = (el + 90.0) / m.elevationStepDeg, fc = (az + 180.0) / m.azimuthStepDeg;
          const int r0 = static_cast<int>(std::lround(fr)), c0 = static_cast<int>(std::lround(fc));
          bool ok = true;
          int quadrants = 0;
          for (int dr = -1; dr <= 1 && ok; ++dr) {
            const int row = r0 + dr;
            if (row < 0 || row >= m.rows) continue;
            for (int dc = -1; dc <= 1 && ok; ++dc) {
              const int col = ((c0 + dc) % m.columns + m.columns) % m.columns;
              const float range = m.at(row, col);
              if (std::isnan(range)) continue;
              if (!(static_cast<double>(range) > r + margin)) {
                ok = false;
                break;
              }
              // The quadrant of the beam around the voxel's direction (a beam on an axis counts for both sides).
              const double er = row - fr, ec = (c0 + dc) - fc;
              quadrants |= (er <= 0 && ec <= 0 ? 1 : 0) | (er <= 0 && ec >= 0 ? 2 : 0) | (er >= 0 && ec <= 0 ? 4 : 0) |
                           (er >= 0 && ec >= 0 ? 8 : 0);
            }
          }
          if (ok && quadrants == 15) {
            inFan[k] = 1;
            break;
          }
        }
      }
    });
    for (std::size_t k = 0; k < airCands.size(); ++k) {
      if (inFan[k]) {
        v[airCands[k]] = kInferredTransparent;
        ++result.stats.fanAir;
      }
    }
  }

  if (inference_) {
    const std::vector<std::uint8_t> base = v;
    const Grid B(g, base);
    // Heights that hold observed floor.
    std::vector<char> floorLevel(static_cast<std::size_t>(B.nz), 0);
    for (int z = 0; z + 1 < B.nz; ++z) {
      for (int y = 0; y < B.ny && !floorLevel[static_cast<std::size_t>(z)]; ++y)
        for (int x = 0; x < B.nx; ++x)
          if (B.floorAt(x, y, z)) {
            floorLevel[static_cast<std::size_t>(z)] = 1;
            break;
          }
    }
    // The unknown voxel at (x, y, z) is a candidate when its first non-unknown voxel above
    // (within 8) is air: the number of unknown voxels between, or -1 when it is no candidate.
    constexpr int kMaxAbove = 8;
    auto unknownAbove = [&](int x, int y, int z) {
      if (B.at(x, y, z) != kUnknown) return -1;
      int a = 0;
      while (a < kMaxAbove && z + 1 + a < B.nz && B.at(x, y, z + 1 + a) == kUnknown) ++a;
      return z + 1 + a < B.nz && isAir(B.at(x, y, z + 1 + a)) ? a : -1;
    };
    auto isCandidate = [&](int x, int y, int z) { return unknownAbove(x, y, z) >= 0; };
    std::vector<Candidate> cands;
    for (int z = 0; z + 1 < B.nz; ++z) {
      if (!floorLevel[static_cast<std::size_t>(z)]) continue;
      for (int y = 0; y < B.ny; ++y)
        for (int x = 0; x < B.nx; ++x) {
          const int a = unknownAbove(x, y, z);
          if (a >= 0) cands.push_back({x, y, z, a});
        }
    }
    result.stats.candidates = cands.size();
    // The floor a gap ends on, within two voxel layers of the candidate's height (a floor slopes
    // or is noisy by a voxel or two over a gap): its height, or kNoFloor. Above the candidate's
    // height the column must be solid up to it (unseen, or a riser another station saw), below it
    // air down to it.
    constexpr int kNoFloor = std::numeric_limits<int>::min();
    // `up` (>= 2) voxel layers are looked up: toward the station the gap may end on the edge of a
    // step down, up to the highest step (setMaxStepDown) above the candidate.
    auto floorHeight = [&](int x, int y, int z, int up) {
      if (!B.g.contains(x, y, z)) return kNoFloor;
      if (B.floorAt(x, y, z)) return z;
      bool air = true, solid = true;
      for (int dz = 1; dz <= up && (air || solid); ++dz) {
        air = air && dz <= 2 && isAir(B.at(x, y, z - dz + 1));
        const std::uint8_t above = B.at(x, y, z + dz - 1);
        solid = solid && (above == kUnknown || isSolid(above));
        if (air && B.floorAt(x, y, z - dz)) return z - dz;
        if (solid && B.floorAt(x, y, z + dz)) return z + dz;
      }
      return kNoFloor;
    };
    const int stepLayers = std::max(2, static_cast<int>(std::floor(maxStepDown_ / g.voxelSize + 1e-9)));
    // Distance (voxels) along `dir` from the candidate to the next row of floor returns: the first
    // step whose column, or a column within `band` voxels of it across the walk, is floor. The
    // returns of one scan line lie `band` apart along it, so the row is found between them. A
    // column on the walk that is neither a candidate nor floor (transparent at floor height: a
    // beam went through the floor plane) ends the walk without floor: infinity. So does `limit`.
    auto reach = [&](const Candidate& c, double dx, double dy, double limit, int band, int up, int& level, bool& onLine) {
      const double x0 = c.x + 0.5, y0 = c.y + 0.5;
      level = kNoFloor;
      onLine = true;
      int lastX = c.x, lastY = c.y;
      for (double t = 0.5; t <= limit + 1.0; t += 0.5) {
        const double px = x0 + t * dx, py = y0 + t * dy;
        const int x = static_cast<int>(std::floor(px)), y = static_cast<int>(std::floor(py));
        if (x == lastX && y == lastY) continue;
        lastX = x, lastY = y;
        if (!isCandidate(x, y, c.z)) {
          level = floorHeight(x, y, c.z, up);
          return level != kNoFloor ? t : std::numeric_limits<double>::infinity();
        }
        for (int k = 1; k <= band; ++k) {
          for (const int side : {-1, 1}) {
            const int bx = static_cast<int>(std::floor(px - side * k * dy)), by = static_cast<int>(std::floor(py + side * k * dx));
            level = floorHeight(bx, by, c.z, up);
            if (level != kNoFloor) {
              onLine = false;
              return t;
            }
          }
        }
      }
      return std::numeric_limits<double>::infinity();
    };
    const double s = g.voxelSize;
    std::vector<std::vector<std::pair<std::size_t, std::uint8_t>>> decided((cands.size() + 4095) / 4096);
    detail::parallelChunks(cands.size(), 4096, threads_, [&](std::size_t begin, std::size_t end) {
      auto& mine = decided[begin / 4096];
      for (std::size_t i = begin; i < end; ++i) {
        const Candidate& c = cands[i];
        for (const EvidenceStation& st : stations_) {
          if (!st.sampling.known()) continue;
          const Eigen::Vector3d p = (st.pose.position - g.origin) / s;
          const double h = p.z() - (c.z + 1);
          const double vx = c.x + 0.5 - p.x(), vy = c.y + 0.5 - p.y();
          const double d = std::hypot(vx, vy);
          if (h < 0.5 || d < 1.0) continue;
          if (st.maxRange > 0.0 && std::hypot(d, h) * s > st.maxRange) continue;
          const double el = st.sampling.elevationStepDeg * kPi / 180.0, az = st.sampling.azimuthStepDeg * kPi / 180.0;
          const double ux = vx / d, uy = vy / d;
          bool accepted = false;
          double gapLen = 0.0;
          int nearFloor = kNoFloor;  // the floor the gap ends on toward the station
          {
            // Along the radial direction: the rows of returns (one per elevation step) are
            // (h^2 + d^2) / h * step apart; along each row the returns are d * azimuth step
            // apart, the band within which the walk looks for the row. The walks go no farther
            // than the widest gap that could be accepted (the spacing grows with the distance).
            auto spacing = [&](double dd) { return (h * h + dd * dd) / h * el; };
            const int band = std::min(16, static_cast<int>(std::ceil(0.5 * (d + spacing(d)) * az)));
            // The shadow of a step down toward the station is at most stepLayers * d / (h - stepLayers)
            // (its edge no higher than stepLayers above the candidate, no farther than the candidate).
            const double shadowMax = h - stepLayers > 0.5 ? stepLayers * d / (h - stepLayers) : 0.0;
            const double limit = spacing(d + spacing(d) + margin_ + 1.0) + shadowMax + margin_ + 1.0;
            int la = 0, lb = 0;
            // Away from the station the far floor is within two layers (a slope, noise); toward it
            // the near one may be the edge of a step down (whose shadow the gap is).
            bool aOnLine = true, bOnLine = true;
            const double a = reach(c, ux, uy, limit, band, 2, la, aOnLine);
            const double b = reach(c, -ux, -uy, limit, band, stepLayers, lb, bOnLine);
            // The candidate's height lies between the two ends' floors (or one voxel below both:
            // grazing beams carve the layer a floor surface lies in, between its returns). One layer
            // below, an end found beside the walk must lie beyond the candidate's own neighbours:
            // floor right beside it is a floor's edge, the candidate in the edge's shadow (a walk
            // along the edge finds that floor beside it at both ends).
            const bool ends = std::isfinite(a) && std::isfinite(b);  // la and lb are heights only then
            const bool below = ends && c.z < std::min(la, lb);
            const bool besideEdge = below && ((!aOnLine && a <= 1.0) || (!bOnLine && b <= 1.0));
            // Between the heights of a slope or of noise (two layers), but behind a step up toward
            // the station the shadowed floor is the lower floor going on: no higher than it.
            const int highest = ends && lb - la > 2 ? la : std::max(la, lb);
            if (ends && c.z >= std::min(la, lb) - 1 && c.z <= highest && !besideEdge) {
              const double gap = a + b - 1.0;  // unknown voxels between the two rows
              // A step down away from the station (the near floor higher than the far one) hides
              // the floor behind its edge: the shadow of a step of dz voxels seen from h above the
              // edge at distance e is dz * e / h long, and no beam of this station enters it.
              double shadow = 0.0;
              const double hEdge = p.z() - (lb + 1);
              if (lb > la && hEdge > 0.5) shadow = static_cast<double>(lb - la) * (d - b) / hEdge;
              if (gap <= spacing(d + a) + shadow + margin_) {
                // Below the edge of a step higher than the floor's noise, the unknown column may not
                // reach the near floor's layer: that column is the step's riser (solid under an
                // edge voxel no beam hit), not its shadow.
                accepted = lb - la <= 2 || c.z + c.above < lb;
                gapLen = gap;
                nearFloor = lb;
              }
            }
          }
          if (!accepted) continue;
          // The unknown voxels above may be no more than the beam over the gap leaves (or the
          // step whose shadow it is).
          const double allowedAbove = std::ceil((gapLen + 1.0) * h / d) + 3.0;
          if (c.above > allowedAbove) continue;
          // The station sees the place: the segment from the scanner to a point above the
          // candidate crosses air. The point is lifted above the layer the grazing beams leave
          // unknown between their returns (d * step high: the beam to the next row of returns
          // passes that high over this one), so the test asks about walls, not about the sieve.
          // Behind the edge of a step up toward the station the place lies in the step's shadow:
          // the question is then whether the station sees over that edge.
          const double lift = std::min(std::ceil(d * el) + 1.0, std::max(0.0, h - 1.0));
          const int top = std::max(c.z + 1 + c.above, nearFloor > c.z ? nearFloor + 1 : 0);
          const Eigen::Vector3d target(c.x + 0.5, c.y + 0.5, top + lift + 0.5);
          if (!segmentThroughAir(B, p, target)) continue;
          mine.emplace_back(B.index(c.x, c.y, c.z), kInferredHard);
          for (int k = 1; k <= c.above; ++k) mine.emplace_back(B.index(c.x, c.y, c.z + k), kInferredTransparent);
          break;
        }
      }
    });
    for (const auto& chunk : decided) {
      for (const auto& [i, value] : chunk) {
        if (base[i] == kUnknown) v[i] = std::max(v[i], value);
      }
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (base[i] != kUnknown) continue;
      result.stats.inferredFloor += v[i] == kInferredHard ? 1 : 0;
      result.stats.inferredAir += v[i] == kInferredTransparent ? 1 : 0;
    }
  }
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out = std::move(result);
}

}  // namespace voxnav
