// evaluateCarving: a carved model against the model it was scanned from.
//
// What: per-class counts and their cross-tabulation with the truth's air and hard voxels, and the
// share of the truth's visible surface (hard voxels with an air face neighbour) that was observed
// hard, exactly or within one voxel.
//
// How: one pass over the grid for the cross-tabulation and the surface test (6 neighbour reads per
// truth hard voxel), and for surface voxels not carved hard a scan of their 26-neighbourhood.
//
// Cost: O(voxels) time, no extra memory.

#include <voxnav/carving/carving_evaluation.h>

#include <algorithm>
#include <stdexcept>

namespace voxnav {

CarvingEvaluation evaluateCarving(const VoxelModel& carved, const VoxelModel& truth) {
  if (!(carved.geometry() == truth.geometry())) {
    throw std::invalid_argument("evaluateCarving: the carved grid " + carved.geometry().describe() +
                                " differs from the truth's " + truth.geometry().describe());
  }
  CarvingEvaluation ev;
  ev.carved = countClasses(carved);
  const GridGeometry& g = truth.geometry();
  const int nx = g.dims.x(), ny = g.dims.y(), nz = g.dims.z();
  auto truthAir = [&](int x, int y, int z) { return g.contains(x, y, z) && truth.at(x, y, z) != kHard; };
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const std::size_t i = g.index(x, y, z);
        const std::uint8_t c = carved[i];
        if (truth[i] != kHard) {
          ++ev.truthAir;
          if (c == kTransparent) ++ev.airTransparent;
          else if (c == kUnknown) ++ev.airUnknown;
          else if (c == kCarvedHard) ++ev.airHard;
          else if (c == kInferredTransparent) ++ev.airInferredTransparent;
          else if (c == kInferredHard) ++ev.airInferredHard;
          continue;
        }
        ++ev.truthHard;
        if (c == kTransparent) ++ev.hardTransparent;
        if (c == kInferredTransparent) ++ev.hardInferredTransparent;
        if (c == kInferredHard) ++ev.hardInferredHard;
        const bool surface = truthAir(x - 1, y, z) || truthAir(x + 1, y, z) || truthAir(x, y - 1, z) ||
                             truthAir(x, y + 1, z) || truthAir(x, y, z - 1) || truthAir(x, y, z + 1);
        if (!surface) continue;
        ++ev.truthSurface;
        if (c == kCarvedHard) {
          ++ev.surfaceObserved;
          ++ev.surfaceNearHard;
          continue;
        }
        bool near = false;
        for (int dz = -1; dz <= 1 && !near; ++dz) {
          for (int dy = -1; dy <= 1 && !near; ++dy) {
            for (int dx = -1; dx <= 1 && !near; ++dx) {
              near = carved.get(x + dx, y + dy, z + dz, kUnknown) == kCarvedHard;
            }
          }
        }
        if (near) ++ev.surfaceNearHard;
      }
    }
  }
  return ev;
}

}  // namespace voxnav
