#pragma once
/// \file direct_kernel.h
/// \brief Benchmark-only: the naive peer of findFloorCandidates, the paper's kernel applied as a
///        direct 3D convolution.
///
/// What: the floor candidates of section 3: hard voxels whose kernel (the origin at the bottom of
/// the stick) covers no other blocking voxel. The same set as findFloorCandidates(model, scheme,
/// kernel, Mode::Actor), in the same order (column x + nx * y, then z).
///
/// How: for every hard voxel, every tap of the kernel is tested: the stick (0, 0, 1..stick) and
/// the cylinder, every (dx, dy) with kernel.inDisk(dx, dy) at dz = stick + 1 .. stick +
/// cylinderHeight (2,144 taps for the pedestrian at 5 cm). The count of blocking voxels under the
/// taps is the paper's convolution minus the origin: the voxel is a candidate when it is 0.
/// Outside the grid counts as air for ClassScheme::Model and as unknown (blocking) for
/// ClassScheme::Carved, as in NavigableSpace. Voxels whose whole kernel lies inside the grid use
/// precomputed linear offsets; the others test the bounds per tap.
///
/// Modes: FullConvolution counts every tap (the operation as the paper states it);
/// StopAtFirstBlocked stops at the first blocking tap (the obvious shortcut of a direct test).
///
/// Cost: O(hard voxels * taps) for FullConvolution; StopAtFirstBlocked is O(hard voxels +
/// candidates * taps) in practice (inside a wall or slab the first tap, right above, blocks).
/// Memory: the taps and the output.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include <voxnav/core/voxel_class.h>
#include <voxnav/navigation/actor.h>

namespace voxnav::bench {

enum class DirectMode { FullConvolution, StopAtFirstBlocked };

/// The kernel's taps besides the origin: the stick bottom-up, then the cylinder slice by slice.
[[nodiscard]] inline std::vector<Eigen::Vector3i> kernelTaps(const ActorKernel& k) {
  std::vector<Eigen::Vector3i> taps;
  for (int dz = 1; dz <= k.stick; ++dz) taps.emplace_back(0, 0, dz);
  const int R = k.reach();
  for (int dz = k.stick + 1; dz <= k.air(); ++dz) {
    for (int dy = -R; dy <= R; ++dy) {
      for (int dx = -R; dx <= R; ++dx) {
        if (k.inDisk(dx, dy)) taps.emplace_back(dx, dy, dz);
      }
    }
  }
  return taps;
}

/// The floor candidates by direct convolution; see the file comment.
/// \param[in] model  the grid; \param[in] scheme its classes; \param[in] k the actor's kernel.
/// \return candidate voxel indices, sorted by column (x + nx * y) and then by z.
[[nodiscard]] inline std::vector<Eigen::Vector3i> directFloorCandidates(const VoxelModel& model, ClassScheme scheme,
                                                                        const ActorKernel& k, DirectMode mode) {
  const GridGeometry& g = model.geometry();
  const int nx = g.dims.x(), ny = g.dims.y(), nz = g.dims.z();
  const std::vector<Eigen::Vector3i> taps = kernelTaps(k);
  std::vector<std::ptrdiff_t> offsets;
  offsets.reserve(taps.size());
  for (const Eigen::Vector3i& t : taps) {
    offsets.push_back(static_cast<std::ptrdiff_t>(t.x()) +
                      static_cast<std::ptrdiff_t>(nx) *
                          (static_cast<std::ptrdiff_t>(t.y()) + static_cast<std::ptrdiff_t>(ny) * t.z()));
  }
  std::array<std::uint8_t, 256> blocks{};
  for (int v = 0; v < 256; ++v)
    blocks[static_cast<std::size_t>(v)] = isBlocking(static_cast<std::uint8_t>(v), scheme) ? 1 : 0;
  const std::uint8_t outside = scheme == ClassScheme::Carved ? 1 : 0;
  const bool stop = mode == DirectMode::StopAtFirstBlocked;
  const int R = k.reach(), top = k.air();
  const std::uint8_t* data = model.data();

  std::vector<Eigen::Vector3i> out;
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const std::size_t i = g.index(x, y, z);
        if (!isHard(data[i], scheme)) continue;
        unsigned count = 0;
        if (x >= R && y >= R && x + R < nx && y + R < ny && z + top < nz) {
          const std::uint8_t* p = data + i;
          for (const std::ptrdiff_t o : offsets) {
            count += blocks[p[o]];
            if (stop && count != 0) break;
          }
        } else {
          for (const Eigen::Vector3i& t : taps) {
            const int tx = x + t.x(), ty = y + t.y(), tz = z + t.z();
            count += g.contains(tx, ty, tz) ? blocks[data[g.index(tx, ty, tz)]] : outside;
            if (stop && count != 0) break;
          }
        }
        if (count == 0) out.emplace_back(x, y, z);
      }
    }
  }
  const long lnx = nx;
  std::sort(out.begin(), out.end(), [lnx](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    const long ca = a.x() + lnx * a.y(), cb = b.x() + lnx * b.y();
    return ca != cb ? ca < cb : a.z() < b.z();
  });
  return out;
}

}  // namespace voxnav::bench
