// One pass over the navigable floor voxels: each is placed (stair, storey or elsewhere) from its
// centre and top, and looked up in both fields. O(floor voxels x (stairs + storeys)).

#include <voxnav/pipeline/floor_census.h>

#include <algorithm>
#include <cmath>

namespace voxnav::pipeline {
namespace {

/// Storey s (0 ..), stair k (storeys + k), or -1 (elsewhere).
int placeOf(const BuildingPlaces& places, const GridGeometry& g, const Eigen::Vector3i& v) {
  const Eigen::Vector3d c = g.center(v);
  for (std::size_t k = 0; k < places.stairs.size(); ++k) {
    if (places.stairs[k].contains(c.x(), c.y())) return static_cast<int>(places.storeyFloorZ.size() + k);
  }
  const double top = c.z() + 0.5 * g.voxelSize;
  for (std::size_t s = 0; s < places.storeyFloorZ.size(); ++s) {
    if (std::abs(top - places.storeyFloorZ[s]) <= g.voxelSize) return static_cast<int>(s);
  }
  return -1;
}

}  // namespace

FloorCensus floorCensus(const BuildingPlaces& places, const NavigableSpaceResult& space, const DistanceFieldResult& first,
                        const DistanceFieldResult& nearest, const std::vector<Route>& routes) {
  FloorCensus c;
  const int storeys = static_cast<int>(places.storeyFloorZ.size());
  c.storeyArea.assign(places.storeyFloorZ.size(), 0.0);
  c.stairArea.assign(places.stairs.size(), 0.0);
  c.storeyMaxFirst.assign(places.storeyFloorZ.size(), 0.0f);
  c.storeyMaxNearest.assign(places.storeyFloorZ.size(), 0.0f);
  c.nearestExitFloor.assign(nearest.exits.size(), 0);
  const GridGeometry& g = space.geometry;
  const double cell = g.voxelSize * g.voxelSize;
  for (const Eigen::Vector3i& v : space.floor()) {
    const Eigen::Vector3d p = g.center(v);
    if (places.hole.contains(p.x(), p.y())) ++c.holeFloorVoxels;
    const int at = placeOf(places, g, v);
    if (at >= storeys) {
      c.stairArea[static_cast<std::size_t>(at - storeys)] += cell;
    } else if (at >= 0) {
      const auto s = static_cast<std::size_t>(at);
      c.storeyArea[s] += cell;
      c.storeyMaxFirst[s] = std::max(c.storeyMaxFirst[s], first.at(v.x(), v.y(), v.z()));
      c.storeyMaxNearest[s] = std::max(c.storeyMaxNearest[s], nearest.at(v.x(), v.y(), v.z()));
    } else {
      c.otherArea += cell;
    }
    const std::uint32_t i = nearest.space.find(v.x(), v.y(), v.z());
    if (i != ColumnRuns::npos && nearest.nearestExit[i] < c.nearestExitFloor.size()) ++c.nearestExitFloor[nearest.nearestExit[i]];
  }
  for (const Route& r : routes) {
    if (!r.reached) continue;
    ++c.routesReached;
    c.meanRoute += r.length;
    c.meanSmoothed += r.smoothedLength;
  }
  if (c.routesReached > 0) {
    c.meanRoute /= static_cast<double>(c.routesReached);
    c.meanSmoothed /= static_cast<double>(c.routesReached);
  }
  return c;
}

}  // namespace voxnav::pipeline
