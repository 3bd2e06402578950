// The voxel scene and the mesh scene of the same world, the mesh being the exact boundary of the
// voxels (voxelSurfaceMesh), must measure the same distances: exactly the same surface, so they
// differ only by float rounding, except for beams that graze an edge or a corner, where rounding
// decides whether the beam touches the voxel. Those must be rare, and are counted.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <voxnav/simulation/mesh_scene.h>
#include <voxnav/sensor/scanner.h>
#include <voxnav/simulation/voxel_scene.h>

#include "scan_worlds.h"

namespace voxnav {
namespace {

struct Agreement {
  std::size_t beams = 0, hits = 0, hitMissDisagree = 0, beyondVoxel = 0, beyondMillimetre = 0;
  double worstOfTheRest = 0.0;
};

Agreement compare(const RayScene& a, const RayScene& b, const Eigen::Vector3f& origin, const ScannerModel& scanner) {
  std::vector<Eigen::Vector3f> dirs;
  for (int r = 0; r < scanner.rows; ++r)
    for (int c = 0; c < scanner.columns; ++c) dirs.push_back(scanner.direction(r, c).cast<float>());
  RayBatch batch;
  batch.origin = origin;
  batch.directions = dirs.data();
  batch.count = dirs.size();
  batch.tNear = static_cast<float>(scanner.minRange);
  batch.tFar = static_cast<float>(scanner.maxRange);
  RayHits ha, hb;
  a.intersect(batch, ha, false, 0);
  b.intersect(batch, hb, false, 0);
  Agreement g;
  g.beams = dirs.size();
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const bool fa = std::isfinite(ha.distance[i]), fb = std::isfinite(hb.distance[i]);
    if (fa != fb) {
      ++g.hitMissDisagree;
      continue;
    }
    if (!fa) continue;
    ++g.hits;
    const double diff = std::abs(static_cast<double>(ha.distance[i]) - hb.distance[i]);
    if (diff > 0.05) ++g.beyondVoxel;
    if (diff > 1e-3) ++g.beyondMillimetre;
    else g.worstOfTheRest = std::max(g.worstOfTheRest, diff);
  }
  return g;
}

TEST(SceneAgreement, VoxelAndMeshScenesOfABuildingAgreeWithinAVoxel) {
  ScannerModel scanner = ScannerModel::demo();
  scanner.rows = 361;  // down to -90: the floor too
  Agreement total;
  int stations = 0;
  for (unsigned seed : {1u, 2u, 3u}) {
    auto model = test::buildingModel(seed);
    const VoxelScene voxels(model, ClassScheme::Model);
    const MeshScene mesh(voxelSurfaceMesh(*model, kHard));
    for (const Eigen::Vector3f& station : {Eigen::Vector3f(2.3f, 2.9f, 1.55f), Eigen::Vector3f(6.2f, 1.5f, 1.2f), Eigen::Vector3f(6.0f, 4.5f, 2.6f)}) {
      // Stations near furniture (within minRange) would start beams inside it, where the scenes
      // differ by definition (the voxel scene hits at tNear, the mesh the far side).
      const Eigen::Vector3i v = model->geometry().voxelOf(station.cast<double>());
      if (voxels.emptyRadius(v.x(), v.y(), v.z()) < 8) continue;
      ++stations;
      const Agreement g = compare(voxels, mesh, station, scanner);
      total.beams += g.beams;
      total.hits += g.hits;
      total.hitMissDisagree += g.hitMissDisagree;
      total.beyondVoxel += g.beyondVoxel;
      total.beyondMillimetre += g.beyondMillimetre;
      total.worstOfTheRest = std::max(total.worstOfTheRest, g.worstOfTheRest);
    }
  }
  RecordProperty("beams", static_cast<int>(total.beams));
  RecordProperty("hit_miss_disagree", static_cast<int>(total.hitMissDisagree));
  RecordProperty("beyond_voxel", static_cast<int>(total.beyondVoxel));
  std::printf("[agreement] %d stations, %zu beams, %zu hits in both, %zu hit/miss disagreements, %zu beyond 5 cm, %zu beyond 1 mm, "
              "worst of the rest %.3g m\n",
              stations, total.beams, total.hits, total.hitMissDisagree, total.beyondVoxel, total.beyondMillimetre,
              total.worstOfTheRest);
  ASSERT_GE(stations, 6);
  EXPECT_GT(total.hits, total.beams * 8 / 10);              // windows, door and skylight let some beams out
  EXPECT_LT(total.hits, total.beams - total.beams / 200);   // ...at least 0.5 % of them
  EXPECT_LE(total.hitMissDisagree, total.beams / 1000);     // grazing beams: < 0.1 %
  EXPECT_LE(total.beyondVoxel, total.beams / 1000);         // < 0.1 % differ by more than a voxel
  EXPECT_LT(total.worstOfTheRest, 1e-4);                    // the others: float rounding of the same surface
}

}  // namespace
}  // namespace voxnav
