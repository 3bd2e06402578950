#pragma once
/// \file floor_census.h
/// \brief Where a building's navigable floor lies, storey by storey and stair by stair, and how far
///        each storey is from its exits: the office demo's checks and report table.

#include <cstddef>
#include <vector>

#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/navigation/routes.h>

namespace voxnav::pipeline {

/// An axis-aligned rectangle in plan (m, world x and y), half-open: [x0, x1) x [y0, y1).
struct PlanRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  [[nodiscard]] bool contains(double x, double y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

/// The places of a building a census counts floor in (m, world frame).
struct BuildingPlaces {
  std::vector<double> storeyFloorZ;  ///< top of each storey's floor slab
  std::vector<PlanRect> stairs;      ///< each stair's run in plan: floor over it counts as the stair's
  PlanRect hole;                     ///< a shaft through every slab (an elevator): expected to hold no floor
};

/// What one navigation found, per place of the building. Areas in m^2, distances in m.
struct FloorCensus {
  std::vector<double> storeyArea;  ///< navigable floor per storey (the floor voxel's top within one voxel of the storey's floor)
  std::vector<double> stairArea;   ///< navigable floor over each stair's run
  double otherArea = 0.0;          ///< navigable floor elsewhere (expected 0)
  std::size_t holeFloorVoxels = 0;  ///< navigable floor voxels over the hole (expected 0)
  std::vector<float> storeyMaxFirst;    ///< per storey: the farthest floor voxel in field `first`
  std::vector<float> storeyMaxNearest;  ///< per storey: the farthest floor voxel in field `nearest`
  std::vector<std::size_t> nearestExitFloor;  ///< per exit of field `nearest`: floor voxels it is nearest to
  std::size_t routesReached = 0;
  double meanRoute = 0.0, meanSmoothed = 0.0;  ///< mean descent / smoothed length of the routes that reached an exit
};

/// Counts the navigable floor of `space` by place. A floor voxel over a stair's run belongs to the
/// stair (the first that contains it); else to the storey whose floor is within one voxel of the
/// voxel's top; else elsewhere.
/// \param[in] first   a field over `space` (e.g. to the main entrance alone).
/// \param[in] nearest a field over `space` to all exits.
/// \param[in] routes  routes over `nearest`.
[[nodiscard]] FloorCensus floorCensus(const BuildingPlaces& places, const NavigableSpaceResult& space,
                                      const DistanceFieldResult& first, const DistanceFieldResult& nearest,
                                      const std::vector<Route>& routes);

}  // namespace voxnav::pipeline
