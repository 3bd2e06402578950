/// \file mesh_voxelizer.cpp
/// \brief MeshVoxelizer: surface voxels by separating axes, closed volumes by winding numbers.
///
/// Coordinates. Every vertex is taken to grid units, q = (p - origin) / voxelSize, so voxel
/// (i, j, k) is the box [i, i+1] x [j, j+1] x [k, k+1]. For the surface each box is shrunk by
/// kTieShift on every side and each axis-aligned triangle moved by 2 kTieShift against its normal
/// (the header's tie-break); the filling uses the unmoved vertices, which adjacent triangles
/// share exactly.
///
/// Surface (cost: O(triangles + candidate voxels)). For one triangle let d be the axis its normal
/// is most aligned with and a, b the other two. For each strip a in [i, i+1] the triangle's exact
/// b-range inside the strip is found by clipping its three edges to the strip; for each cell
/// (i, j) of the strip inside that range the triangle's plane spans a d-range over the cell's
/// four corners, and since |n_d| >= |n| / sqrt(3) that range holds at most about three voxels.
/// Only those candidates are tested with the separating axis theorem, so a long sliver costs
/// what it covers, not its bounding box. The grid's z slabs are cut into chunks; a triangle is
/// listed in every chunk its z-range meets and rasterized there clipped to the chunk, so each
/// thread writes its own slabs only.
///
/// Filling (cost: O(triangles + plan cells covered + crossings log crossings)). Each triangle's
/// plan projection is rasterized at the column centres (i + 1/2, j + 1/2) on a 1/256-voxel
/// fixed-point lattice with exact integer edge functions and the top-left rule (an edge on the
/// boundary belongs to the triangle that sees it as a "top" or "left" edge), so a vertical line
/// through a shared edge or vertex of a closed surface meets exactly one of the triangles there.
/// At each covered centre the triangle's height is a crossing with weight -sign(n_z) (entering a
/// solid from below through a face whose normal points down adds one). Per column the crossings
/// are sorted by height and summed upwards: a voxel centre with a positive sum is inside. Chunks
/// of rows of columns are the units of parallel work.

#include <voxnav/builders/mesh_voxelizer.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include <voxnav/core/parallel.h>

namespace voxnav {
namespace {

using Vec3 = Eigen::Vector3d;

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The tie-break move of a triangle in grid units (the header): a triangle that lies in a plane
/// of constant x, y or z (within kTieShift) moves 2 kTieShift along that axis, against its normal.
Vec3 tieMove(const std::array<Vec3, 3>& c) {
  const Vec3 n = (c[1] - c[0]).cross(c[2] - c[0]);
  for (int k = 0; k < 3; ++k) {
    const double extent = std::max({c[0][k], c[1][k], c[2][k]}) - std::min({c[0][k], c[1][k], c[2][k]});
    if (extent < kTieShift && n[k] != 0.0) return Vec3::Unit(k) * (n[k] > 0 ? -2.0 * kTieShift : 2.0 * kTieShift);
  }
  return Vec3::Zero();
}

/// The triangles' vertices in grid units (see the file header): as given (`corners`, for the
/// filling) and with the tie-break move (`surface`).
struct GridTriangles {
  std::vector<std::array<Vec3, 3>> corners, surface;

  GridTriangles(const TriangleMesh& mesh, const GridGeometry& g) {
    corners.resize(mesh.triangles.size());
    surface.resize(mesh.triangles.size());
    const double inv = 1.0 / g.voxelSize;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      auto& c = corners[t];
      for (int k = 0; k < 3; ++k) {
        const Vec3 p = mesh.vertices[static_cast<std::size_t>(mesh.triangles[t][k])].cast<double>();
        c[static_cast<std::size_t>(k)] = (p - g.origin) * inv;
      }
      for (std::size_t k = 0; k < 3; ++k) surface[t][k] = c[k] + tieMove(c);
    }
  }
};

/// Closed voxel range [lo, hi] of a closed interval [a, b] in grid units.
inline int firstVoxel(double a) { return static_cast<int>(std::ceil(a)) - 1; }
inline int lastVoxel(double b) { return static_cast<int>(std::floor(b)); }

/// Per-chunk counters, summed after the parallel loop.
struct SurfaceCounters {
  std::size_t tests = 0, overlaps = 0, marked = 0;
};

/// The b-range of triangle `tri` inside the strip a in [lo, hi] (a line when lo == hi: the chord);
/// false when they do not meet.
bool stripRange(const std::array<Vec3, 3>& tri, int a, int b, double lo, double hi, double& bLo, double& bHi) {
  bLo = std::numeric_limits<double>::infinity();
  bHi = -bLo;
  for (int e = 0; e < 3; ++e) {
    const Vec3& p = tri[static_cast<std::size_t>(e)];
    const Vec3& q = tri[static_cast<std::size_t>((e + 1) % 3)];
    const double pa = p[a], qa = q[a];
    double t0 = 0.0, t1 = 1.0;
    if (pa == qa) {
      if (pa < lo || pa > hi) continue;
    } else {
      double u0 = (lo - pa) / (qa - pa), u1 = (hi - pa) / (qa - pa);
      if (u0 > u1) std::swap(u0, u1);
      t0 = std::max(t0, u0);
      t1 = std::min(t1, u1);
      if (t0 > t1) continue;
    }
    const double b0 = p[b] + t0 * (q[b] - p[b]), b1 = p[b] + t1 * (q[b] - p[b]);
    bLo = std::min({bLo, b0, b1});
    bHi = std::max({bHi, b0, b1});
  }
  return bLo <= bHi;
}

/// Marks in `model` every voxel of the clip box [clipLo, clipHi] (inclusive) that the triangle overlaps.
void rasterizeSurface(const std::array<Vec3, 3>& tri, const Eigen::Vector3i& clipLo, const Eigen::Vector3i& clipHi,
                      VoxelModel& model, SurfaceCounters& counters) {
  const Vec3 bmin = tri[0].cwiseMin(tri[1]).cwiseMin(tri[2]);
  const Vec3 bmax = tri[0].cwiseMax(tri[1]).cwiseMax(tri[2]);
  Eigen::Vector3i lo, hi;
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::max(clipLo[k], firstVoxel(bmin[k]));
    hi[k] = std::min(clipHi[k], lastVoxel(bmax[k]));
    if (lo[k] > hi[k]) return;
  }
  const Vec3 n = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
  int d = 0;
  n.cwiseAbs().maxCoeff(&d);
  const int a = (d + 1) % 3, b = (d + 2) % 3;
  const double planeOffset = n.dot(tri[0]);
  const GridGeometry& g = model.geometry();
  // The projection on (a, b), counter-clockwise: (a, b, d) is a cyclic order, so its signed area
  // has the sign of n[d].
  const double orient = n[d] > 0 ? 1.0 : -1.0;
  auto edge = [&](int e, double pa, double pb) {
    const Vec3& p = tri[static_cast<std::size_t>(e)];
    const Vec3& q = tri[static_cast<std::size_t>((e + 1) % 3)];
    return orient * ((q[a] - p[a]) * (pb - p[b]) - (q[b] - p[b]) * (pa - p[a]));
  };
  constexpr double eta = kTieShift;
  // A triangle in a plane of constant d (most faces of a building) needs only a 2D test.
  const bool flat = n[a] == 0.0 && n[b] == 0.0;
  const double triLoA = std::min({tri[0][a], tri[1][a], tri[2][a]}), triHiA = std::max({tri[0][a], tri[1][a], tri[2][a]});
  const double triLoB = std::min({tri[0][b], tri[1][b], tri[2][b]}), triHiB = std::max({tri[0][b], tri[1][b], tri[2][b]});
  auto squareOverlaps = [&](double sa0, double sa1, double sb0, double sb1) {
    if (triLoA > sa1 || triHiA < sa0 || triLoB > sb1 || triHiB < sb0) return false;
    for (int e = 0; e < 3; ++e) {
      // The edge's outward normal: the square is outside when all its corners are.
      const double m = std::max({edge(e, sa0, sb0), edge(e, sa1, sb0), edge(e, sa1, sb1), edge(e, sa0, sb1)});
      if (m < 0.0) return false;
    }
    return true;
  };
  const double base = planeOffset / n[d], ca = -n[a] / n[d], cb = -n[b] / n[d];
  // One overlap found: the voxel becomes hard (counted once when it was air).
  const auto mark = [&](const Eigen::Vector3i& voxelIndex) {
    ++counters.overlaps;
    std::uint8_t& voxel = model[g.index(voxelIndex)];
    counters.marked += voxel != kHard;
    voxel = kHard;
  };
  Eigen::Vector3i v;
  for (int i = lo[a]; i <= hi[a]; ++i) {
    double bLo = 0.0, bHi = 0.0;
    if (!stripRange(tri, a, b, i, i + 1.0, bLo, bHi)) continue;
    const int j0 = std::max(lo[b], firstVoxel(bLo)), j1 = std::min(hi[b], lastVoxel(bHi));
    // Cells whose (shrunk) square the projection covers: those inside the chords at both of the
    // strip's (shrunk) sides, the projection being convex.
    const double a0 = i + eta, a1 = i + 1 - eta;
    double c0Lo = 0, c0Hi = 0, c1Lo = 0, c1Hi = 0;
    const bool chords = stripRange(tri, a, b, a0, a0, c0Lo, c0Hi) && stripRange(tri, a, b, a1, a1, c1Lo, c1Hi);
    const double coverLo = std::max(c0Lo, c1Lo), coverHi = std::min(c0Hi, c1Hi);
    for (int j = j0; j <= j1; ++j) {
      v[a] = i;
      v[b] = j;
      // A covered cell: the triangle over it is its plane, so a box overlaps exactly when the
      // plane's d-range over the square meets the box's.
      const double b0 = j + eta, b1 = j + 1 - eta;
      const bool covered = chords && b0 > coverLo && b1 < coverHi;
      const double ea = eta * (covered ? 1.0 : 0.0);
      // The plane's d over the cell's corners: linear, so the extremes are at corners.
      const double da0 = ca * (i + ea), da1 = ca * (i + 1 - ea);
      const double db0 = cb * (j + ea), db1 = cb * (j + 1 - ea);
      double dLo = base + std::min(da0, da1) + std::min(db0, db1);
      double dHi = base + std::max(da0, da1) + std::max(db0, db1);
      if (covered) {
        const int k0 = std::max(lo[d], static_cast<int>(std::ceil(dLo - 1 + eta))),
                  k1 = std::min(hi[d], static_cast<int>(std::floor(dHi - eta)));
        for (int k = k0; k <= k1; ++k) {
          v[d] = k;
          mark(v);
        }
        continue;
      }
      dLo = std::max(dLo, bmin[d]);
      dHi = std::min(dHi, bmax[d]);
      const int k0 = std::max(lo[d], firstVoxel(dLo)), k1 = std::min(hi[d], lastVoxel(dHi));
      if (flat) {
        // In a plane of constant d: the separating axes are the square's two and the three edge
        // normals in (a, b), and the box's d-range must hold the plane.
        ++counters.tests;
        if (!squareOverlaps(a0, a1, b0, b1)) continue;
        for (int k = std::max(k0, static_cast<int>(std::ceil(tri[0][d] - 1 + eta)));
             k <= std::min(k1, static_cast<int>(std::floor(tri[0][d] - eta))); ++k) {
          v[d] = k;
          mark(v);
        }
        continue;
      }
      for (int k = k0; k <= k1; ++k) {
        v[d] = k;
        ++counters.tests;
        if (triangleOverlapsBox(v.cast<double>(), tri[0], tri[1], tri[2], kTieShift)) mark(v);
      }
    }
  }
}

/// Lists, for each chunk of `chunk` layers along `axis`, the triangles whose voxel range along
/// that axis meets it (compressed rows: chunk c's triangles are items[begin[c] .. begin[c+1])).
struct Buckets {
  std::vector<std::size_t> begin;
  std::vector<std::uint32_t> items;
};

Buckets bucketTriangles(const std::vector<std::array<Vec3, 3>>& corners, int axis, int layers, int chunk) {
  const int chunks = (layers + chunk - 1) / chunk;
  Buckets out;
  out.begin.assign(static_cast<std::size_t>(chunks) + 1, 0);
  auto range = [&](const std::array<Vec3, 3>& t, int& c0, int& c1) {
    const double mn = std::min({t[0][axis], t[1][axis], t[2][axis]});
    const double mx = std::max({t[0][axis], t[1][axis], t[2][axis]});
    const int v0 = std::max(0, firstVoxel(mn)), v1 = std::min(layers - 1, lastVoxel(mx));
    if (v0 > v1) return false;
    c0 = v0 / chunk;
    c1 = v1 / chunk;
    return true;
  };
  for (const auto& t : corners) {
    int c0 = 0, c1 = 0;
    if (range(t, c0, c1))
      for (int c = c0; c <= c1; ++c) ++out.begin[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 1; c < out.begin.size(); ++c) out.begin[c] += out.begin[c - 1];
  out.items.resize(out.begin.back());
  std::vector<std::size_t> fill(out.begin.begin(), out.begin.end() - 1);
  for (std::size_t t = 0; t < corners.size(); ++t) {
    int c0 = 0, c1 = 0;
    if (range(corners[t], c0, c1))
      for (int c = c0; c <= c1; ++c) out.items[fill[static_cast<std::size_t>(c)]++] = static_cast<std::uint32_t>(t);
  }
  return out;
}

/// Layers per chunk: small enough for a few chunks per thread, at least 4 layers.
int chunkLayers(int layers, int threads) { return std::max(4, layers / std::max(1, 8 * threads)); }

// ---- filling ------------------------------------------------------------------------------------

/// Fixed-point plan coordinates: 1/256 voxel.
constexpr std::int64_t kFixed = 256;

struct PlanPoint {
  std::int64_t x, y;
};

/// Twice the signed area of (p, q, c): > 0 when c is left of p -> q.
inline std::int64_t edgeFunction(const PlanPoint& p, const PlanPoint& q, const PlanPoint& c) {
  return (q.x - p.x) * (c.y - p.y) - (q.y - p.y) * (c.x - p.x);
}

/// The top-left rule for a counter-clockwise triangle: of the two directions of a shared edge
/// exactly one owns it.
inline bool ownsEdge(const PlanPoint& p, const PlanPoint& q) { return q.y < p.y || (q.y == p.y && q.x > p.x); }

struct Crossing {
  std::uint32_t column;  ///< x + nx * (y - first row of the chunk)
  std::uint32_t part;    ///< the closed part the triangle belongs to
  float z;               ///< height in grid units
  std::int8_t weight;    ///< +1 entering a solid going up, -1 leaving
};

/// Appends the crossings of one triangle with the vertical lines through the column centres of
/// rows [row0, row1).
void rasterizePlan(const std::array<Vec3, 3>& tri, std::uint32_t part, int nx, int row0, int row1,
                   std::vector<Crossing>& out) {
  std::array<PlanPoint, 3> p{};
  for (std::size_t k = 0; k < 3; ++k)
    p[k] = {std::llround(tri[k].x() * kFixed), std::llround(tri[k].y() * kFixed)};
  std::int64_t area = edgeFunction(p[0], p[1], p[2]);
  if (area == 0) return;  // vertical in plan: no line crosses it
  const std::int8_t weight = area > 0 ? -1 : 1;  // normal up: leaving a solid going up
  std::array<std::size_t, 3> order{0, 1, 2};
  if (area < 0) std::swap(order[1], order[2]);
  const PlanPoint a = p[order[0]], b = p[order[1]], c = p[order[2]];
  const bool ownAB = ownsEdge(a, b), ownBC = ownsEdge(b, c), ownCA = ownsEdge(c, a);
  const Vec3 n = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
  const double zMin = std::min({tri[0].z(), tri[1].z(), tri[2].z()}), zMax = std::max({tri[0].z(), tri[1].z(), tri[2].z()});
  const std::int64_t minX = std::min({a.x, b.x, c.x}), maxX = std::max({a.x, b.x, c.x});
  const std::int64_t minY = std::min({a.y, b.y, c.y}), maxY = std::max({a.y, b.y, c.y});
  // Centres (kFixed * i + kFixed / 2) inside [min, max].
  auto firstCentre = [](std::int64_t v) {
    return static_cast<int>(std::ceil((static_cast<double>(v) - kFixed / 2) / kFixed));
  };
  auto lastCentre = [](std::int64_t v) {
    return static_cast<int>(std::floor((static_cast<double>(v) - kFixed / 2) / kFixed));
  };
  const int j0 = std::max(row0, firstCentre(minY)), j1 = std::min(row1 - 1, lastCentre(maxY));
  const int i0 = std::max(0, firstCentre(minX)), i1 = std::min(nx - 1, lastCentre(maxX));
  for (int j = j0; j <= j1; ++j) {
    const std::int64_t cy = kFixed * j + kFixed / 2;
    // The x-interval of the triangle on this row (doubles), widened by one centre for safety;
    // the exact decision is the edge functions'.
    double xl = std::numeric_limits<double>::infinity(), xr = -xl;
    const std::array<PlanPoint, 3> ring{a, b, c};
    for (std::size_t e = 0; e < 3; ++e) {
      const PlanPoint& u = ring[e];
      const PlanPoint& w = ring[(e + 1) % 3];
      if ((u.y <= cy && w.y >= cy) || (w.y <= cy && u.y >= cy)) {
        double x = 0.0;
        if (u.y == w.y) {
          xl = std::min({xl, static_cast<double>(u.x), static_cast<double>(w.x)});
          xr = std::max({xr, static_cast<double>(u.x), static_cast<double>(w.x)});
          continue;
        }
        x = static_cast<double>(u.x) + static_cast<double>(cy - u.y) * static_cast<double>(w.x - u.x) /
                                            static_cast<double>(w.y - u.y);
        xl = std::min(xl, x);
        xr = std::max(xr, x);
      }
    }
    if (!(xl <= xr)) continue;
    const int ia = std::max(i0, static_cast<int>(std::floor((xl - kFixed / 2) / kFixed))),
              ib = std::min(i1, static_cast<int>(std::ceil((xr - kFixed / 2) / kFixed)));
    for (int i = ia; i <= ib; ++i) {
      const PlanPoint centre{kFixed * i + kFixed / 2, cy};
      const std::int64_t e0 = edgeFunction(a, b, centre), e1 = edgeFunction(b, c, centre),
                         e2 = edgeFunction(c, a, centre);
      const bool inside = (e0 > 0 || (e0 == 0 && ownAB)) && (e1 > 0 || (e1 == 0 && ownBC)) &&
                          (e2 > 0 || (e2 == 0 && ownCA));
      if (!inside) continue;
      // The height on the plane, kept within the triangle's own heights: the centre is inside the
      // triangle on the snapped lattice, and for a nearly vertical face (|n_z| tiny) the plane
      // extrapolated to a centre just outside the true triangle could be anywhere.
      const double x = i + 0.5, y = j + 0.5;
      const double z = std::clamp(tri[0].z() - (n.x() * (x - tri[0].x()) + n.y() * (y - tri[0].y())) / n.z(), zMin, zMax);
      out.push_back({static_cast<std::uint32_t>(i + static_cast<std::int64_t>(nx) * (j - row0)), part,
                     static_cast<float>(z), weight});
    }
  }
}

struct FillCounters {
  std::size_t filled = 0, unclosed = 0;
};

/// Fills the voxels of rows [row0, row1) whose centres have a positive winding number, counted
/// over the parts that are closed along the column.
void fillRows(const GridTriangles& tris, const std::vector<std::uint32_t>& parts, const Buckets& buckets,
              std::size_t chunk, int row0, int row1, VoxelModel& model, FillCounters& counters) {
  const GridGeometry& g = model.geometry();
  const int nx = g.dims.x(), nz = g.dims.z();
  std::vector<Crossing> crossings;
  for (std::size_t t = buckets.begin[chunk]; t < buckets.begin[chunk + 1]; ++t) {
    const std::uint32_t tri = buckets.items[t];
    rasterizePlan(tris.corners[tri], parts[tri], nx, row0, row1, crossings);
  }
  // Counting sort by column, then each column's few crossings by (part, height).
  const std::size_t columns = static_cast<std::size_t>(nx) * static_cast<std::size_t>(row1 - row0);
  std::vector<std::uint32_t> start(columns + 1, 0);
  for (const Crossing& c : crossings) ++start[c.column + 1];
  for (std::size_t c = 1; c <= columns; ++c) start[c] += start[c - 1];
  std::vector<Crossing> sorted(crossings.size());
  {
    std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
    for (const Crossing& c : crossings) sorted[next[c.column]++] = c;
  }
  auto byPart = [](const Crossing& a, const Crossing& b) { return a.part < b.part; };
  std::vector<Crossing> closed;
  for (std::size_t col = 0; col < columns; ++col) {
    Crossing* first = sorted.data() + start[col];
    Crossing* last = sorted.data() + start[col + 1];
    if (first == last) continue;
    std::sort(first, last, byPart);
    const int x = static_cast<int>(col % static_cast<std::size_t>(nx));
    const int y = row0 + static_cast<int>(col / static_cast<std::size_t>(nx));
    // The crossings of the parts that are closed along this column (balanced), by height.
    closed.clear();
    for (Crossing* s = first; s != last;) {
      Crossing* e = s;
      int balance = 0;
      while (e != last && e->part == s->part) balance += (e++)->weight;
      if (balance != 0) ++counters.unclosed;
      else closed.insert(closed.end(), s, e);
      s = e;
    }
    if (closed.empty()) continue;
    std::sort(closed.begin(), closed.end(), [](const Crossing& a, const Crossing& b) { return a.z < b.z; });
    int winding = 0;
    std::size_t c = 0;
    for (int k = std::max(0, static_cast<int>(std::floor(closed[0].z - 0.5f))); k < nz && c < closed.size(); ++k) {
      const float centre = static_cast<float>(k) + 0.5f;
      while (c < closed.size() && closed[c].z < centre) winding += closed[c++].weight;
      if (winding > 0) {
        std::uint8_t& voxel = model[g.index(x, y, k)];
        counters.filled += voxel != kHard;
        voxel = kHard;
      }
    }
  }
}

/// Closed parts when the caller names none: triangles joined by vertices at the same position
/// (not index: many exporters repeat a vertex per face), by union-find.
std::vector<std::uint32_t> connectedParts(const TriangleMesh& mesh) {
  std::vector<std::uint32_t> parent(mesh.triangles.size());
  for (std::uint32_t t = 0; t < parent.size(); ++t) parent[t] = t;
  auto root = [&](std::uint32_t t) {
    while (parent[t] != t) t = parent[t] = parent[parent[t]];
    return t;
  };
  struct Key {
    float x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint32_t b[3];
      std::memcpy(b, &k, sizeof b);
      return (static_cast<std::size_t>(b[0]) * 73856093u) ^ (static_cast<std::size_t>(b[1]) * 19349663u) ^
             (static_cast<std::size_t>(b[2]) * 83492791u);
    }
  };
  std::unordered_map<Key, std::uint32_t, KeyHash> firstTriangle;
  firstTriangle.reserve(mesh.vertices.size());
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& v = mesh.vertices[static_cast<std::size_t>(mesh.triangles[t][k])];
      const auto [it, inserted] = firstTriangle.emplace(Key{v.x(), v.y(), v.z()}, t);
      if (!inserted) {
        const std::uint32_t a = root(t), b = root(it->second);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  for (std::uint32_t t = 0; t < parent.size(); ++t) parent[t] = root(t);
  return parent;
}

}  // namespace

bool triangleOverlapsBox(const Vec3& lo, const Vec3& a, const Vec3& b, const Vec3& c, double shrink) {
  const double h = 0.5 - shrink;
  const Vec3 centre = lo + Vec3::Constant(0.5);
  const std::array<Vec3, 3> v{a - centre, b - centre, c - centre};
  // The box's face normals: the triangle's bounding box against the box.
  for (int k = 0; k < 3; ++k) {
    if (std::min({v[0][k], v[1][k], v[2][k]}) > h || std::max({v[0][k], v[1][k], v[2][k]}) < -h) return false;
  }
  // The triangle's plane.
  const std::array<Vec3, 3> e{v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  const Vec3 n = e[0].cross(e[1]);
  if (std::abs(n.dot(v[0])) > h * n.cwiseAbs().sum()) return false;
  // The nine cross products of the box's axes with the triangle's edges.
  for (int k = 0; k < 3; ++k) {
    const Vec3 axisK = Vec3::Unit(k);
    for (const Vec3& edge : e) {
      const Vec3 axis = axisK.cross(edge);
      if (axis.squaredNorm() == 0.0) continue;
      const double p0 = axis.dot(v[0]), p1 = axis.dot(v[1]), p2 = axis.dot(v[2]);
      const double r = h * axis.cwiseAbs().sum();
      if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
    }
  }
  return true;
}

GridGeometry meshGridGeometry(const TriangleMesh& mesh, double voxelSize, int padding) {
  if (!(voxelSize > 0.0) || !std::isfinite(voxelSize))
    throw std::invalid_argument("meshGridGeometry: voxel size must be > 0 m, got " + std::to_string(voxelSize));
  if (padding < 0) throw std::invalid_argument("meshGridGeometry: padding must be >= 0, got " + std::to_string(padding));
  if (mesh.triangles.empty()) throw std::invalid_argument("meshGridGeometry: the mesh has no triangle");
  Vec3 mn = Vec3::Constant(std::numeric_limits<double>::infinity()), mx = -mn;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= mesh.vertices.size())
        throw std::invalid_argument("meshGridGeometry: a triangle indexes vertex " + std::to_string(t[k]) + " of " +
                                    std::to_string(mesh.vertices.size()));
      const Vec3 p = mesh.vertices[static_cast<std::size_t>(t[k])].cast<double>();
      if (!p.allFinite()) throw std::invalid_argument("meshGridGeometry: a vertex is not finite");
      mn = mn.cwiseMin(p);
      mx = mx.cwiseMax(p);
    }
  }
  GridGeometry g;
  g.voxelSize = voxelSize;
  Vec3 counts;
  for (int k = 0; k < 3; ++k) {
    // The voxels the surface reaches: a face on a voxel boundary marks the voxel on its solid's
    // side, so a bound on a boundary needs no voxel beyond it.
    // Within kTieShift counts as on the boundary (float vertices: 2.7f / 0.1 is 27.0000005).
    const double lo = std::floor(mn[k] / voxelSize + kTieShift);
    const double hi = std::max(lo, std::ceil(mx[k] / voxelSize - kTieShift) - 1.0);
    counts[k] = hi - lo + 1.0 + 2.0 * padding;
    g.origin[k] = (lo - padding) * voxelSize;
  }
  // In double until checked: a mesh in millimetres read as metres, or a stray vertex at 1e30, is a
  // MemoryLimitError with the size it needs, not a wrapped int.
  g.dims = checkedGridDims(counts, "meshGridGeometry: the grid around the mesh at " + std::to_string(voxelSize) + " m");
  return g;
}

VoxelModel voxelizeMesh(const TriangleMesh& mesh, const GridGeometry& geometry, const MeshVoxelizeOptions& options,
                        MeshVoxelizerStats* stats) {
  geometry.validate("voxelizeMesh");
  MeshVoxelizerStats st;
  st.triangles = mesh.triangles.size();
  VoxelModel model(geometry, kAir);
  const int threads = detail::resolveThreads(options.threads);
  const auto t0 = std::chrono::steady_clock::now();
  const GridTriangles tris(mesh, geometry);
  const Eigen::Vector3i dims = geometry.dims;
  for (const auto& t : tris.corners) {
    if ((t[1] - t[0]).cross(t[2] - t[0]).squaredNorm() == 0.0) ++st.degenerateTriangles;
    const Vec3 mn = t[0].cwiseMin(t[1]).cwiseMin(t[2]), mx = t[0].cwiseMax(t[1]).cwiseMax(t[2]);
    bool outside = false;
    for (int k = 0; k < 3; ++k) outside = outside || lastVoxel(mx[k]) < 0 || firstVoxel(mn[k]) >= dims[k];
    if (outside) ++st.outsideTriangles;
  }

  // Surface: chunks of z slabs.
  {
    const int chunk = chunkLayers(dims.z(), threads);
    const Buckets buckets = bucketTriangles(tris.surface, 2, dims.z(), chunk);
    const std::size_t chunks = buckets.begin.size() - 1;
    std::vector<SurfaceCounters> counters(chunks);
    detail::parallelFor(chunks, threads, [&](std::size_t c) {
      const Eigen::Vector3i clipLo(0, 0, static_cast<int>(c) * chunk);
      const Eigen::Vector3i clipHi(dims.x() - 1, dims.y() - 1, std::min(dims.z(), (static_cast<int>(c) + 1) * chunk) - 1);
      SurfaceCounters local;  // not counters[c] in the loop: neighbours share a cache line
      for (std::size_t i = buckets.begin[c]; i < buckets.begin[c + 1]; ++i) {
        const auto& t = tris.surface[buckets.items[i]];
        if ((t[1] - t[0]).cross(t[2] - t[0]).squaredNorm() == 0.0) continue;
        rasterizeSurface(t, clipLo, clipHi, model, local);
      }
      counters[c] = local;
    });
    for (const SurfaceCounters& c : counters) {
      st.overlapTests += c.tests;
      st.overlaps += c.overlaps;
      st.surfaceVoxels += c.marked;
    }
  }
  st.secondsSurface = secondsSince(t0);

  if (options.fill == MeshFill::Closed) {
    const auto t1 = std::chrono::steady_clock::now();
    if (!options.parts.empty() && options.parts.size() != mesh.triangles.size())
      throw std::invalid_argument("voxelizeMesh: " + std::to_string(options.parts.size()) + " parts for " +
                                  std::to_string(mesh.triangles.size()) + " triangles");
    const std::vector<std::uint32_t> parts = options.parts.empty() ? connectedParts(mesh) : options.parts;
    const int chunk = chunkLayers(dims.y(), threads);
    const Buckets buckets = bucketTriangles(tris.corners, 1, dims.y(), chunk);
    const std::size_t chunks = buckets.begin.size() - 1;
    std::vector<FillCounters> counters(chunks);
    detail::parallelFor(chunks, threads, [&](std::size_t c) {
      const int row0 = static_cast<int>(c) * chunk, row1 = std::min(dims.y(), row0 + chunk);
      FillCounters local;
      fillRows(tris, parts, buckets, c, row0, row1, model, local);
      counters[c] = local;
    });
    for (const FillCounters& c : counters) {
      st.filledVoxels += c.filled;
      st.unclosedColumns += c.unclosed;
    }
    st.secondsFill = secondsSince(t1);
  }
  if (stats != nullptr) *stats = st;
  return model;
}

void MeshVoxelizer::validate() const {
  if (!mesh_) fail("no input mesh; call setInputMesh() first");
  if (mesh_->triangles.empty()) badInput("the input mesh has no triangle");
  if (geometry_) {
    if (!geometry_->valid()) badParameter("geometry", "must be a valid grid, got " + geometry_->describe());
  } else {
    if (!(voxelSize_ > 0.0) || !std::isfinite(voxelSize_))
      badParameter("voxelSize", "must be > 0 m, got " + number(voxelSize_));
    if (padding_ < 0) badParameter("padding", "must be >= 0 voxels, got " + std::to_string(padding_));
  }
  if (options_.threads < 0) badParameter("threads", "must be >= 0 (0: all), got " + std::to_string(options_.threads));
  if (!options_.parts.empty() && options_.parts.size() != mesh_->triangles.size())
    badParameter("triangleParts", "must hold one part per triangle (" + std::to_string(mesh_->triangles.size()) +
                                      "), got " + std::to_string(options_.parts.size()));
}

void MeshVoxelizer::compute(VoxelModel& model) {
  validate();
  const GridGeometry g = geometry_ ? *geometry_ : meshGridGeometry(*mesh_, voxelSize_, padding_);
  model = voxelizeMesh(*mesh_, g, options_, &stats_);
}

}  // namespace voxnav
