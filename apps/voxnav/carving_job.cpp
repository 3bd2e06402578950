#include "carving_job.h"

#include <filesystem>

#include <voxnav/io/image_file.h>
#include <voxnav/render/render.h>

#include "cli.h"
#include "json_summary.h"

namespace voxnav::cli {

std::vector<std::string> writeCarvedPictures(const VoxelModel& carved, const std::string& outDir,
                                             const std::string& prefix, double cutZ) {
  std::vector<std::string> written;
  for (const pipeline::NamedImage& p : pipeline::carvedPictures(carved, cutZ)) {
    io::writePng((std::filesystem::path(outDir) / (prefix + p.name)).string(), p.image);
    written.push_back(prefix + p.name);
  }
  return written;
}

nlohmann::json carvingJson(const CarvedModel& c) {
  const ClassCounts n = countClasses(c.model);
  const CarvingStats& s = c.stats;
  return {{"grid", gridJson(c.model.geometry())},
          {"voxels", {{"unknown", n.unknown}, {"transparent", n.transparent}, {"hard", n.hard}}},
          {"scan_count", s.scans},
          {"beams", s.beams()},
          {"returns", s.returns},
          {"returns_outside_grid", s.returnsOutside},
          {"misses", s.misses},
          {"misses_carved", s.missesCarved},
          {"beams_stopped", s.beamsStopped},
          {"voxel_visits", s.voxelSteps},
          {"voxels_asked", s.voxelsAsked},
          {"voxel_tests", s.voxelTests},
          {"beams_per_second", s.seconds > 0.0 ? static_cast<double>(s.beams()) / s.seconds : 0.0}};
}

nlohmann::json evidenceJson(const EvidenceStats& stats) {
  nlohmann::json st = nlohmann::json::array();
  for (const StationPrior& p : stats.stations) {
    nlohmann::json j = {{"name", p.name},
                        {"applied", p.applied},
                        {"sampling", {{"elevation_step_deg", p.sampling.elevationStepDeg},
                                      {"azimuth_step_deg", p.sampling.azimuthStepDeg},
                                      {"lowest_elevation_deg", p.sampling.lowestElevationDeg},
                                      {"highest_elevation_deg", p.sampling.highestElevationDeg},
                                      {"blind_cone_deg", p.sampling.blindConeDeg()},
                                      {"estimated", p.sampling.estimated}}}};
    if (p.applied) {
      j["floor_z_m"] = p.floorZ;
      j["blind_cone_radius_m"] = p.coneRadius;
      j["ring_openings"] = p.openings;
      j["inferred_air_voxels"] = p.air;
      j["inferred_floor_voxels"] = p.floor;
    } else {
      j["why_not"] = p.why;
    }
    st.push_back(j);
  }
  return {{"station_prior", st},
          {"prior_air_voxels", stats.priorAir},
          {"prior_floor_voxels", stats.priorFloor},
          {"air_candidates", stats.airCandidates},
          {"fan_air_voxels", stats.fanAir},
          {"inference_candidates", stats.candidates},
          {"inferred_floor_voxels", stats.inferredFloor},
          {"inferred_air_voxels", stats.inferredAir}};
}

nlohmann::json truthJson(const pipeline::TruthComparison& c) {
  const CarvingEvaluation& e = c.classes;
  const double cell = c.truthSpace->geometry.voxelSize * c.truthSpace->geometry.voxelSize;
  return {{"truth_hard", e.truthHard},
          {"truth_air", e.truthAir},
          {"truth_surface", e.truthSurface},
          {"surface_observed", e.surfaceObserved},
          {"surface_observed_fraction", e.surfaceObservedFraction()},
          {"surface_within_one_voxel_fraction", e.surfaceNearFraction()},
          {"air_transparent", e.airTransparent},
          {"air_recovered_fraction", e.airRecoveredFraction()},
          {"air_unknown", e.airUnknown},
          {"errors", {{"truth_hard_carved_transparent", e.hardTransparent}, {"truth_air_carved_hard", e.airHard}}},
          {"hard_precision", e.hardPrecision()},
          {"navigable_floor",
           {{"carved_m2", static_cast<double>(c.floors.found) * cell},
            {"truth_m2", static_cast<double>(c.floors.truth) * cell},
            {"common_m2", static_cast<double>(c.floors.common) * cell},
            {"precision", c.floors.precision()},
            {"recall", c.floors.recall()},
            {"iou", c.floors.iou()}}}};
}

}  // namespace voxnav::cli
