// measureStations (study_job.h): evaluateStations with a simulating scan source, then the
// navigable space, distance field and routes on the final carved model.

#include "study_job.h"

#include <cmath>

#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/routes.h>
#include <voxnav/pipeline/station_evaluation.h>
#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/simulation/scan_simulator.h>

#include "cli.h"

namespace voxnav::cli {

SetResult measureStations(const std::string& name, const std::vector<Station>& stations, const std::shared_ptr<const VoxelModel>& model,
                  const VoxelScene& scene, const ScannerModel& scanner, const Eigen::Vector3d& exit,
                  const std::vector<Eigen::Vector3d>& sources, const std::vector<double>& storeyZ, int threads,
                          bool everyStep) {
  Stopwatch sw;
  SetResult r;
  r.name = name;
  r.stations = stations.size();
  ScanSimulator sim;
  sim.setScene(scene);
  sim.setScanner(scanner);
  sim.setThreads(threads);
  pipeline::StationEvaluationSettings es;
  es.keepAt = exit;
  es.everyStep = everyStep;
  es.threads = threads;
  const pipeline::StationEvaluation ev = pipeline::evaluateStations(*model, stations.size(), [&](std::size_t k) {
    ScanResult s;
    sim.simulate(stations[k], s);
    return scanCloudFrom(s);
  }, es);
  for (const pipeline::StationEvaluationRow& row : ev.rows) {
    r.iou.push_back(row.floors.iou());
    r.iouAt.push_back(row.stations);
    if (r.forIou90 == 0 && row.floors.iou() >= 0.9) r.forIou90 = row.stations;
    if (r.forIou95 == 0 && row.floors.iou() >= 0.95) r.forIou95 = row.stations;
  }
  if (!ev.rows.empty()) {
    r.floors = ev.rows.back().floors;
    r.surfaceObserved = ev.rows.back().surfaceObserved;
  }
  // Routes from the sources to the exit, and whether the component at the exit holds every storey.
  const VoxelModel& carved = ev.completed.model.empty() ? ev.carved.model : ev.completed.model;
  NavigableSpace ns;
  ns.setInputGrid(carved, ClassScheme::Carved);
  ns.keepContaining(exit);
  auto space = std::make_shared<NavigableSpaceResult>();
  try {
    ns.compute(*space);
  } catch (const std::invalid_argument&) {
    r.seconds = sw.seconds();
    return r;  // nothing navigable at the exit
  }
  const double s = space->geometry.voxelSize;
  r.storeysJoined = true;
  for (const double z : storeyZ) {
    std::size_t at = 0;
    for (const StoreyArea& sa : space->storeys(0.0)) at += std::isfinite(sa.floorZ) && std::abs(sa.floorZ - z) < 1.5 * s ? sa.voxels : 0;
    r.storeysJoined = r.storeysJoined && at > 0;
  }
  DistanceField df;
  df.setInputSpace(space);
  df.addExit(exit, "exit");
  auto field = std::make_shared<DistanceFieldResult>();
  try {
    df.compute(*field);
    RoutePlanner rp;
    rp.setInputField(field);
    for (const Route& route : rp.routes(sources)) r.routable += route.reached ? 1 : 0;
  } catch (const std::invalid_argument&) {
  }
  r.seconds = sw.seconds();
  return r;
}

std::string countOrNever(std::size_t n) { return n == 0 ? std::string("not reached") : std::to_string(n); }

}  // namespace voxnav::cli
