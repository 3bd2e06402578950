// The carving evaluation workflows: NavigableSpace on the carved and the truth model (unknown
// blocks, a floor must be observed hard), compareFloors, and for the study a distance field and
// routes on the carved model. Costs are those of the operators.

#include <voxnav/pipeline/carving_study.h>

#include <stdexcept>

#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/routes.h>

namespace voxnav::pipeline {

TruthComparison compareWithTruth(const VoxelModel& carved, const VoxelModel& truth, const std::optional<Eigen::Vector3d>& keepAt) {
  TruthComparison c;
  c.classes = evaluateCarving(carved, truth);
  auto navigateOne = [&keepAt](const VoxelModel& m, ClassScheme scheme) {
    auto grid = std::shared_ptr<const VoxelModel>(&m, [](const VoxelModel*) {});  // borrowed for compute()
    NavigableSpace nav;
    nav.setInputGrid(grid, scheme);
    if (keepAt) nav.keepContaining(*keepAt);
    auto result = std::make_shared<NavigableSpaceResult>();
    nav.compute(*result);
    return result;
  };
  c.carvedSpace = navigateOne(carved, ClassScheme::Carved);
  c.truthSpace = navigateOne(truth, ClassScheme::Model);
  c.floors = compareFloors(*c.carvedSpace, *c.truthSpace);
  return c;
}

StationsStudyRow stationsStudyRow(const VoxelModel& carved, std::size_t stations, const VoxelModel& truth,
                                  const NavigableSpaceResult& truthSpace, const NavigationSettings& nav,
                                  const std::vector<Eigen::Vector3d>& sources) {
  StationsStudyRow row;
  row.stations = stations;
  row.classes = countClasses(carved);
  row.surfaceObserved = evaluateCarving(carved, truth).surfaceObservedFraction();
  NavigableSpace ns;
  auto grid = std::shared_ptr<const VoxelModel>(&carved, [](const VoxelModel*) {});  // borrowed for compute()
  ns.setInputGrid(grid, ClassScheme::Carved);
  ns.setActor(nav.actor);
  {
    ns.keepAllAbove(1.0);
    NavigableSpaceResult all;
    ns.compute(all);
    row.allFloorArea = all.floorArea();
  }
  ns.keepContaining(nav.seedPoint);
  auto space = std::make_shared<NavigableSpaceResult>();
  try {
    ns.compute(*space);
  } catch (const std::invalid_argument&) {
    return row;  // these stations did not observe the seed's surroundings as navigable
  }
  row.floorArea = space->floorArea();
  row.floors = compareFloors(*space, truthSpace);
  DistanceField df;
  df.setInputSpace(space);
  for (const auto& e : nav.exits) df.addExit(e.position, e.name);
  df.setSnapTolerance(nav.snap);
  auto field = std::make_shared<DistanceFieldResult>();
  try {
    df.compute(*field);
  } catch (const std::invalid_argument&) {
    return row;
  }
  row.exitReached = true;
  RoutePlanner rp;
  rp.setInputField(field);
  rp.setSnapTolerance(nav.snap);
  for (const Route& r : rp.routes(sources)) row.routable += r.reached ? 1 : 0;
  return row;
}

}  // namespace voxnav::pipeline
