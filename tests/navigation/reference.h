#pragma once
/// \file reference.h
/// \brief Small, obviously correct reference implementations of the navigation algorithms, for
///        tests only.
///
/// These are written for clarity, not speed: each one is the textbook definition, spelled out
/// loop by loop, with no cleverness the reader has to trust. The optimised implementations in
/// modules/navigation are tested against them on random worlds (style.md, "Tests"). Do not use
/// them outside the tests: their costs are stated below and are meant to be bad.
///
///  - referenceFloorCandidates: the paper's 3D convolution, tap by tap
///    (O(floor voxels * kernel taps): 2,144 taps per floor voxel for the pedestrian at 5 cm).
///  - referenceComponents: breadth-first flood fill (O(voxels * neighbours), 4 bytes per voxel).
///  - referenceChamfer345: Borgefors' iterated two-pass 3-4-5 chamfer distance transform with
///    obstacles (O(passes * voxels * 13)).

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <limits>
#include <map>
#include <vector>

#include <voxnav/core/dense_grid.h>
#include <voxnav/core/voxel_class.h>
#include <voxnav/navigation/actor.h>
#include <voxnav/navigation/connected_components.h>
#include <voxnav/navigation/navigable_space.h>

namespace voxnav::reference {

/// True when voxel (x,y,z) blocks the actor; outside the grid is the scheme's default
/// (navigable_space.h): air (not blocking) for ClassScheme::Model, unknown (blocking) for
/// ClassScheme::Carved.
inline bool blocksAt(const VoxelModel& model, ClassScheme scheme, int x, int y, int z) {
  if (!model.geometry().contains(x, y, z)) return scheme == ClassScheme::Carved;
  return isBlocking(model.at(x, y, z), scheme);
}

/// The floor candidates by direct 3D convolution: for every floor (hard) voxel, every tap of the
/// kernel is tested for a blocking voxel.
///  - Actor mode: the stick is (0, 0, 1..stick); the cylinder is every (dx, dy) with
///    kernel.inDisk(dx, dy) at dz = stick+1 .. stick+cylinderHeight. The floor voxel itself is the
///    kernel's origin and is not tested (it is the hard voxel we stand on).
///  - AirLayer mode: a floor voxel whose voxel above is not blocking.
/// \return the candidates (voxel indices) sorted by column (x + nx*y), then z, like
///         findFloorCandidates.
inline std::vector<Eigen::Vector3i> referenceFloorCandidates(const VoxelModel& model, ClassScheme scheme,
                                                             const ActorKernel& kernel, NavigableSpace::Mode mode) {
  const Eigen::Vector3i d = model.dims();
  const int R = kernel.reach();
  std::vector<Eigen::Vector3i> out;
  // Loop y, x outside and z inside: that is the documented order (column, then z).
  for (int y = 0; y < d.y(); ++y) {
    for (int x = 0; x < d.x(); ++x) {
      for (int z = 0; z < d.z(); ++z) {
        if (!isHard(model.at(x, y, z), scheme)) continue;
        bool free = true;
        if (mode == NavigableSpace::Mode::AirLayer) {
          free = !blocksAt(model, scheme, x, y, z + 1);
        } else {
          for (int dz = 1; dz <= kernel.stick && free; ++dz) {
            if (blocksAt(model, scheme, x, y, z + dz)) free = false;
          }
          for (int dz = kernel.stick + 1; dz <= kernel.stick + kernel.cylinderHeight && free; ++dz) {
            for (int dy = -R; dy <= R && free; ++dy) {
              for (int dx = -R; dx <= R && free; ++dx) {
                if (kernel.inDisk(dx, dy) && blocksAt(model, scheme, x + dx, y + dy, z + dz)) free = false;
              }
            }
          }
        }
        if (free) out.emplace_back(x, y, z);
      }
    }
  }
  return out;
}

/// The neighbour offsets of a connectivity: the 26 offsets of the 3x3x3 cube minus the centre,
/// keeping those with at most 1 (Face6), 2 (Edge18) or 3 (Vertex26) non-zero coordinates.
inline std::vector<Eigen::Vector3i> neighbourOffsets(Connectivity conn) {
  const int maxNonZero = conn == Connectivity::Face6 ? 1 : conn == Connectivity::Edge18 ? 2 : 3;
  std::vector<Eigen::Vector3i> out;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nonZero = (dx != 0) + (dy != 0) + (dz != 0);
        if (nonZero >= 1 && nonZero <= maxNonZero) out.emplace_back(dx, dy, dz);
      }
    }
  }
  return out;
}

/// Connected components by breadth-first flood fill. Seeds are taken in linear-index order, so
/// component c (1-based) is the c-th component met in raster order; that is *not* the label order
/// of labelComponents (which sorts by size): compare partitions up to renumbering.
/// \param[in]  mask the set: voxels != 0.
/// \param[out] sizes voxel count of component c at index c-1 (may be null).
/// \return a label grid: 0 outside the set, 1..K inside.
inline DenseGrid<std::uint32_t> referenceComponents(const DenseGrid<std::uint8_t>& mask, Connectivity conn,
                                                    std::vector<std::size_t>* sizes = nullptr) {
  const GridGeometry& g = mask.geometry();
  DenseGrid<std::uint32_t> label(g, 0u);
  const std::vector<Eigen::Vector3i> offsets = neighbourOffsets(conn);
  std::uint32_t next = 0;
  if (sizes) sizes->clear();
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (mask[i] == 0 || label[i] != 0) continue;
    ++next;
    std::size_t count = 0;
    std::deque<Eigen::Vector3i> queue{g.coords(i)};
    label[i] = next;
    while (!queue.empty()) {
      const Eigen::Vector3i v = queue.front();
      queue.pop_front();
      ++count;
      for (const Eigen::Vector3i& o : offsets) {
        const Eigen::Vector3i n = v + o;
        if (!g.contains(n) || mask.at(n) == 0 || label.at(n) != 0) continue;
        label.at(n) = next;
        queue.push_back(n);
      }
    }
    if (sizes) sizes->push_back(count);
  }
  return label;
}

/// True when two label grids describe the same partition of the same set: the same voxels are
/// labelled, and labels correspond one to one (a bijection between the two label sets).
inline bool samePartition(const DenseGrid<std::uint32_t>& a, const DenseGrid<std::uint32_t>& b) {
  if (a.size() != b.size()) return false;
  std::map<std::uint32_t, std::uint32_t> ab, ba;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if ((a[i] == 0) != (b[i] == 0)) return false;
    if (a[i] == 0) continue;
    const auto ia = ab.emplace(a[i], b[i]).first;  // the existing entry when a[i] was seen before
    const auto ib = ba.emplace(b[i], a[i]).first;
    if (ia->second != b[i] || ib->second != a[i]) return false;
  }
  return true;
}

/// "Unreached or obstacle" in referenceChamfer345.
constexpr int kChamferInf = std::numeric_limits<int>::max();

/// Borgefors' 3-4-5 chamfer distance transform with obstacles, iterated to a fixed point.
/// \param[in] sourceMask   != 0 for source voxels (distances are computed for them).
/// \param[in] destinations voxel indices of the destinations (distance 0); must lie in the grid.
/// \return per voxel: 0 at destinations; for source voxels the chamfer distance (3 per face step,
///         4 per edge step, 5 per corner step, through source voxels only) or kChamferInf when no
///         destination is reachable; kChamferInf for every other voxel (obstacles).
/// How: a forward raster pass (z, y, x ascending) takes each voxel's 13 already-visited neighbours,
/// a backward pass (z, y, x descending) the other 13; only source voxels are updated. Obstacles
/// make one forward/backward pair insufficient, so the pair repeats until no value changes.
inline DenseGrid<int> referenceChamfer345(const DenseGrid<std::uint8_t>& sourceMask,
                                          const std::vector<Eigen::Vector3i>& destinations) {
  const GridGeometry& g = sourceMask.geometry();
  DenseGrid<int> dist(g, kChamferInf);
  for (const Eigen::Vector3i& d : destinations) dist.at(d) = 0;
  std::vector<Eigen::Vector3i> forward, backward;  // neighbours visited before / after in raster order
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const bool earlier = dz < 0 || (dz == 0 && (dy < 0 || (dy == 0 && dx < 0)));
        (earlier ? forward : backward).emplace_back(dx, dy, dz);
      }
    }
  }
  auto weight = [](const Eigen::Vector3i& o) {
    const int nonZero = (o.x() != 0) + (o.y() != 0) + (o.z() != 0);
    return nonZero == 1 ? 3 : nonZero == 2 ? 4 : 5;
  };
  auto relax = [&](int x, int y, int z, const std::vector<Eigen::Vector3i>& offsets) {
    if (sourceMask.at(x, y, z) == 0 || dist.at(x, y, z) == 0) return false;
    int best = dist.at(x, y, z);
    for (const Eigen::Vector3i& o : offsets) {
      const Eigen::Vector3i n(x + o.x(), y + o.y(), z + o.z());
      if (!g.contains(n) || dist.at(n) == kChamferInf) continue;
      if (dist.at(n) + weight(o) < best) best = dist.at(n) + weight(o);
    }
    if (best == dist.at(x, y, z)) return false;
    dist.at(x, y, z) = best;
    return true;
  };
  const Eigen::Vector3i n = g.dims;
  bool changed = true;
  while (changed) {
    changed = false;
    for (int z = 0; z < n.z(); ++z)
      for (int y = 0; y < n.y(); ++y)
        for (int x = 0; x < n.x(); ++x) changed = relax(x, y, z, forward) || changed;
    for (int z = n.z() - 1; z >= 0; --z)
      for (int y = n.y() - 1; y >= 0; --y)
        for (int x = n.x() - 1; x >= 0; --x) changed = relax(x, y, z, backward) || changed;
  }
  return dist;
}

}  // namespace voxnav::reference
