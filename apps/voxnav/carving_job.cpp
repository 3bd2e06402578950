#include "carving_job.h"

#include <cmath>
#include <filesystem>

#include <voxnav/render/render.h>

#include "cli.h"

namespace voxnav::cli {
namespace {

const Rgb kHardGrey{200, 200, 196};
const Rgb kTransparentBlue{120, 180, 230};
const Rgb kUnknownSlate{96, 84, 120};

}  // namespace

std::vector<std::string> writeCarvedPictures(const VoxelModel& carved, const std::string& outDir,
                                             const std::string& prefix, double cutZ) {
  namespace fs = std::filesystem;
  const GridGeometry& g = carved.geometry();
  auto out = [&](const std::string& name) { return (fs::path(outDir) / name).string(); };
  // Each picture draws one derived air/hard model, coloured by class through a label grid.
  VoxelModel shown(g, kAir);
  DenseGrid<std::uint32_t> labels(g, 0u);
  VoxelColouring colours;
  colours.labels = &labels;
  colours.labelColours = {{1, kHardGrey}, {2, kTransparentBlue}, {3, kUnknownSlate}};
  const std::string cut = std::isfinite(cutZ) ? ", cut at " + formatted("%.2f", cutZ) + " m" : std::string();
  struct Picture {
    const char* name;
    std::string title;
    bool hard, transparent, unknown;
  };
  const Picture pictures[] = {
      {"hard.png", "Carved model: hard voxels" + cut, true, false, false},
      {"transparent.png", "Carved model: transparent voxels (crossed by beams)" + cut, false, true, false},
      {"hard_unknown.png", "Carved model: hard + unknown (what blocks an actor)" + cut, true, false, true},
  };
  std::vector<std::string> written;
  for (const Picture& p : pictures) {
    colours.labelNames.clear();
    if (p.hard) colours.labelNames[1] = "hard";
    if (p.transparent) colours.labelNames[2] = "transparent";
    if (p.unknown) colours.labelNames[3] = "unknown";
    for (std::size_t i = 0; i < carved.size(); ++i) {
      const std::uint8_t v = carved[i];
      const bool on = (p.hard && v == kCarvedHard) || (p.transparent && v == kTransparent) || (p.unknown && v == kUnknown);
      shown[i] = on ? kHard : kAir;
      labels[i] = on ? (v == kCarvedHard ? 1u : v == kTransparent ? 2u : 3u) : 0u;
    }
    ObliqueView view;
    view.title = p.title;
    if (std::isfinite(cutZ)) view.maxZ = cutZ;
    const std::string name = prefix + p.name;
    writePng(out(name), renderOblique(shown, ClassScheme::Model, view, colours));
    written.push_back(name);
  }
  return written;
}

nlohmann::json carvingJson(const CarvedModel& c) {
  const ClassCounts n = countClasses(c.model);
  const CarvingStats& s = c.stats;
  return {{"grid", c.model.geometry().describe()},
          {"voxels", {{"unknown", n.unknown}, {"transparent", n.transparent}, {"hard", n.hard}}},
          {"scans", s.scans},
          {"beams", s.beams()},
          {"returns", s.returns},
          {"returns_outside_grid", s.returnsOutside},
          {"misses", s.misses},
          {"misses_carved", s.missesCarved},
          {"voxel_visits", s.voxelSteps},
          {"seconds", s.seconds},
          {"beams_per_second", s.seconds > 0.0 ? static_cast<double>(s.beams()) / s.seconds : 0.0}};
}

TruthComparison compareWithTruth(const VoxelModel& carved, const VoxelModel& truth,
                                 const std::optional<Eigen::Vector3d>& keepAt) {
  TruthComparison c;
  c.classes = evaluateCarving(carved, truth);
  auto navigate = [&keepAt](const VoxelModel& m, ClassScheme scheme) {
    NavigableSpace nav;
    nav.setInputGrid(m, scheme);  // borrowed for compute()
    if (keepAt) nav.keepContaining(*keepAt);
    auto result = std::make_shared<NavigableSpaceResult>();
    nav.compute(*result);
    return result;
  };
  c.carvedSpace = navigate(carved, ClassScheme::Carved);
  c.truthSpace = navigate(truth, ClassScheme::Model);
  c.floors = compareFloors(*c.carvedSpace, *c.truthSpace);
  return c;
}

nlohmann::json truthJson(const TruthComparison& c) {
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
