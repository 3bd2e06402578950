// The targets of a plan (visibility.h): floor cells with their zones, and subsampled surfaces.
//
// Floor cells: the navigable floor voxels (NavigableSpaceResult::floor(), columns in raster order)
// keyed by (x / c, y / c, z) for a cell of c x c voxels; a hash map from key to cell. O(floor voxels).
// Rooms, per storey: a 2D mask of the storey's floor voxels; a two-pass chamfer distance (3-4, in
// thirds of a voxel) to the nearest non-floor pixel (outside the grid is non-floor); the pixels
// farther than the door half-width are labelled by 4-connected flood fill; a breadth-first search
// through the 8-connected floor from all labelled pixels at once gives every floor pixel its
// nearest room; what it does not reach is labelled per connected piece. O(footprint) per storey.
// Surfaces: one pass over the grid per stride^3 block, the first hard voxel with an air face in
// raster order within the block. O(voxels).

#include <voxnav/planning/visibility.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace voxnav {
namespace {

[[noreturn]] void badTargets(const std::string& m) { throw std::invalid_argument("buildTargets: " + m); }

bool isAirAt(const VoxelModel& m, int x, int y, int z) {
  if (!m.geometry().contains(x, y, z)) return true;
  return m.at(x, y, z) == kAir;
}

/// Rooms of one storey's floor mask (nx * ny, 1 = floor): labels 0 .. count-1 per pixel, -1 off the floor.
std::vector<int> roomsOf(const std::vector<std::uint8_t>& mask, int nx, int ny, double voxel, double halfWidth,
                         double minArea, int& count) {
  const std::size_t n = mask.size();
  const int inf = std::numeric_limits<int>::max() / 4;
  std::vector<int> dist(n, 0);
  for (std::size_t i = 0; i < n; ++i) dist[i] = mask[i] ? inf : 0;
  auto at = [&](int x, int y) -> int {
    if (x < 0 || y < 0 || x >= nx || y >= ny) return 0;
    return dist[static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * y];
  };
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      int& d = dist[static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * y];
      if (d == 0) continue;
      d = std::min({d, at(x - 1, y) + 3, at(x, y - 1) + 3, at(x - 1, y - 1) + 4, at(x + 1, y - 1) + 4});
    }
  }
  for (int y = ny - 1; y >= 0; --y) {
    for (int x = nx - 1; x >= 0; --x) {
      int& d = dist[static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * y];
      if (d == 0) continue;
      d = std::min({d, at(x + 1, y) + 3, at(x, y + 1) + 3, at(x + 1, y + 1) + 4, at(x - 1, y + 1) + 4});
    }
  }
  // A pixel's distance (in voxels, to the centre of the nearest non-floor pixel) is dist / 3; its
  // floor reaches half a voxel less far.
  std::vector<int> label(n, -1);
  count = 0;
  const std::size_t minPixels = static_cast<std::size_t>(std::ceil(minArea / (voxel * voxel)));
  std::vector<std::size_t> stack, piece;
  auto flood = [&](std::size_t seed, auto&& inside, int id) {
    piece.clear();
    stack.assign(1, seed);
    label[seed] = id;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      piece.push_back(i);
      const int x = static_cast<int>(i % static_cast<std::size_t>(nx)), y = static_cast<int>(i / static_cast<std::size_t>(nx));
      const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= nx || q[1] >= ny) continue;
        const std::size_t j = static_cast<std::size_t>(q[0]) + static_cast<std::size_t>(nx) * q[1];
        if (label[j] == -1 && inside(j)) {
          label[j] = id;
          stack.push_back(j);
        }
      }
    }
  };
  auto core = [&](std::size_t i) { return mask[i] && (dist[i] / 3.0 - 0.5) * voxel > halfWidth; };
  for (std::size_t i = 0; i < n; ++i) {
    if (label[i] != -1 || !core(i)) continue;
    flood(i, core, count);
    if (piece.size() < minPixels) {
      for (std::size_t j : piece) label[j] = -2;  // too small: not a room; reassigned below
    } else {
      ++count;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (label[i] == -2) label[i] = -1;
  }
  // Nearest room through the floor (8-connected breadth-first search from every room pixel).
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < n; ++i) {
    if (label[i] >= 0) queue.push_back(i);
  }
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const int x = static_cast<int>(i % static_cast<std::size_t>(nx)), y = static_cast<int>(i / static_cast<std::size_t>(nx));
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if ((dx == 0 && dy == 0) || xx < 0 || yy < 0 || xx >= nx || yy >= ny) continue;
        const std::size_t j = static_cast<std::size_t>(xx) + static_cast<std::size_t>(nx) * yy;
        if (mask[j] && label[j] == -1) {
          label[j] = label[i];
          queue.push_back(j);
        }
      }
    }
  }
  // Floor no room reaches: a room per connected piece.
  for (std::size_t i = 0; i < n; ++i) {
    if (mask[i] && label[i] == -1) {
      flood(i, [&](std::size_t j) { return mask[j] != 0; }, count);
      ++count;
    }
  }
  return label;
}

}  // namespace

void buildTargets(const VoxelModel& model, const NavigableSpaceResult& space, const TargetOptions& o, PlanTargets& out) {
  if (model.geometry() != space.geometry) badTargets("the navigable space belongs to another grid");
  if (!(o.cellSize > 0.0) || !std::isfinite(o.cellSize)) badTargets("cell size must be > 0 m");
  if (o.surfaceStride < 1) badTargets("surface stride must be >= 1");
  if (!(o.doorHalfWidth >= 0.0) || !(o.minRoomArea >= 0.0)) badTargets("door half-width and minimum room area must be >= 0");
  out = PlanTargets{};
  const GridGeometry& g = model.geometry();
  out.geometry = g;
  const double s = g.voxelSize;
  const int nx = g.dims.x(), ny = g.dims.y(), nz = g.dims.z();
  const int c = std::max(1, static_cast<int>(std::lround(o.cellSize / s)));

  // Storeys: heights of floor voxel tops holding at least the share.
  for (const StoreyArea& st : space.storeys(o.storeyMinShare)) {
    if (std::isfinite(st.floorZ)) out.storeyZ.push_back(st.floorZ);
  }
  std::sort(out.storeyZ.begin(), out.storeyZ.end());
  auto storeyOf = [&](int z) {
    const double top = g.origin.z() + (z + 1) * s;
    for (std::size_t k = 0; k < out.storeyZ.size(); ++k) {
      if (std::abs(top - out.storeyZ[k]) < 0.5 * s) return static_cast<int>(k);
    }
    return -1;
  };

  // Floor cells.
  const std::vector<Eigen::Vector3i> floor = space.floor();
  std::unordered_map<std::uint64_t, std::uint32_t> cellOf;
  std::vector<std::vector<Eigen::Vector3i>> cells;
  for (const Eigen::Vector3i& v : floor) {
    const std::uint64_t key = (static_cast<std::uint64_t>(v.z()) << 42) | (static_cast<std::uint64_t>(v.y() / c) << 21) |
                              static_cast<std::uint64_t>(v.x() / c);
    auto it = cellOf.find(key);
    if (it == cellOf.end()) {
      it = cellOf.emplace(key, static_cast<std::uint32_t>(cells.size())).first;
      cells.emplace_back();
    }
    cells[it->second].push_back(v);
  }
  out.floorCells = cells.size();
  out.voxelStart.push_back(0);
  for (const auto& cell : cells) {
    Eigen::Vector3d sum(0, 0, 0);
    for (const Eigen::Vector3i& v : cell) {
      sum += g.origin + Eigen::Vector3d((v.x() + 0.5) * s, (v.y() + 0.5) * s, (v.z() + 1) * s);
      out.voxel.push_back(v);
    }
    out.voxelStart.push_back(static_cast<std::uint32_t>(out.voxel.size()));
    // The point is the top-face centre of the voxel nearest to the cell's mean (the first on a
    // tie): a face centre, not a corner shared with voxels that may not be floor.
    const Eigen::Vector3d mean = sum / static_cast<double>(cell.size());
    Eigen::Vector3d best(0, 0, 0);
    double bestD = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3i& v : cell) {
      const Eigen::Vector3d f = g.origin + Eigen::Vector3d((v.x() + 0.5) * s, (v.y() + 0.5) * s, (v.z() + 1) * s);
      const double d = (f - mean).squaredNorm();
      if (d < bestD - 1e-12) {
        bestD = d;
        best = f;
      }
    }
    out.point.push_back(best.cast<float>());
    out.faces.push_back(0);
    out.cellVoxels.push_back(static_cast<std::uint32_t>(cell.size()));
  }

  // Zones: storeys, the stairs, rooms.
  const std::size_t storeys = out.storeyZ.size();
  for (std::size_t k = 0; k < storeys; ++k) {
    PlanZone z;
    z.kind = PlanZone::Kind::Storey;
    z.name = "storey " + std::to_string(k);
    z.storey = static_cast<int>(k);
    z.floorZ = out.storeyZ[k];
    out.zones.push_back(z);
  }
  int stairsZone = -1;
  out.cellZone.assign(out.floorCells, -1);
  out.cellRoom.assign(out.floorCells, -1);
  for (std::size_t ci = 0; ci < out.floorCells; ++ci) {
    const int k = storeyOf(cells[ci].front().z());
    if (k >= 0) {
      out.cellZone[ci] = k;
    } else {
      if (stairsZone < 0) {
        PlanZone z;
        z.kind = PlanZone::Kind::Stairs;
        z.name = "stairs";
        z.floorZ = NAN;
        stairsZone = static_cast<int>(out.zones.size());
        out.zones.push_back(z);
      }
      out.cellZone[ci] = stairsZone;
    }
  }
  const std::size_t columns = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  for (std::size_t k = 0; k < storeys; ++k) {
    std::vector<std::uint8_t> mask(columns, 0);
    for (const Eigen::Vector3i& v : floor) {
      if (storeyOf(v.z()) == static_cast<int>(k)) mask[static_cast<std::size_t>(v.x()) + static_cast<std::size_t>(nx) * v.y()] = 1;
    }
    int rooms = 0;
    const std::vector<int> label = roomsOf(mask, nx, ny, s, o.doorHalfWidth, o.minRoomArea, rooms);
    const int first = static_cast<int>(out.zones.size());
    for (int r = 0; r < rooms; ++r) {
      PlanZone z;
      z.kind = PlanZone::Kind::Room;
      z.name = "room " + std::to_string(k) + "." + std::to_string(r);
      z.storey = static_cast<int>(k);
      z.floorZ = out.storeyZ[k];
      out.zones.push_back(z);
    }
    for (std::size_t ci = 0; ci < out.floorCells; ++ci) {
      if (out.cellZone[ci] != static_cast<int>(k)) continue;
      // The room most of the cell's voxels belong to (the first on a tie).
      int best = -1, bestCount = 0;
      for (const Eigen::Vector3i& v : cells[ci]) {
        const int l = label[static_cast<std::size_t>(v.x()) + static_cast<std::size_t>(nx) * v.y()];
        int cnt = 0;
        for (const Eigen::Vector3i& w : cells[ci]) cnt += label[static_cast<std::size_t>(w.x()) + static_cast<std::size_t>(nx) * w.y()] == l;
        if (l >= 0 && cnt > bestCount) {
          best = l;
          bestCount = cnt;
        }
      }
      if (best >= 0) out.cellRoom[ci] = first + best;
    }
  }
  for (std::size_t ci = 0; ci < out.floorCells; ++ci) {
    for (int zi : {out.cellZone[ci], out.cellRoom[ci]}) {
      if (zi < 0) continue;
      PlanZone& z = out.zones[static_cast<std::size_t>(zi)];
      ++z.cells;
      z.area += static_cast<double>(out.cellVoxels[ci]) * s * s;
      z.centre += out.point[ci].cast<double>();
    }
  }
  for (PlanZone& z : out.zones) {
    if (z.cells > 0) z.centre /= static_cast<double>(z.cells);
  }

  // Surfaces: per stride^3 block the first hard voxel (raster order) with an air face.
  const int k = o.surfaceStride;
  const int dirs[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  for (int bz = 0; bz < nz; bz += k) {
    for (int by = 0; by < ny; by += k) {
      for (int bx = 0; bx < nx; bx += k) {
        bool found = false;
        for (int z = bz; z < std::min(nz, bz + k) && !found; ++z) {
          for (int y = by; y < std::min(ny, by + k) && !found; ++y) {
            for (int x = bx; x < std::min(nx, bx + k) && !found; ++x) {
              if (model.at(x, y, z) == kAir) continue;
              std::uint8_t faces = 0;
              for (int f = 0; f < 6; ++f) {
                if (isAirAt(model, x + dirs[f][0], y + dirs[f][1], z + dirs[f][2])) faces |= static_cast<std::uint8_t>(1u << f);
              }
              if (faces == 0) continue;
              found = true;
              out.point.push_back(g.center({x, y, z}).cast<float>());
              out.faces.push_back(faces);
            }
          }
        }
      }
    }
  }
}

}  // namespace voxnav
