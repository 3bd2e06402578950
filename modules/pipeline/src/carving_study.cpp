// The carving evaluation workflows: NavigableSpace on the carved and the truth model (unknown
// blocks, a floor must be observed hard), compareFloors, and for the study a distance field and
// routes on the carved model. Costs are those of the operators.

#include <voxnav/pipeline/carving_study.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <voxnav/core/format.h>
#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/routes.h>
#include <voxnav/render/oblique.h>

namespace voxnav::pipeline {
namespace {

const Rgb kHardGrey{200, 200, 196};
const Rgb kTransparentBlue{120, 180, 230};
const Rgb kUnknownSlate{96, 84, 120};

}  // namespace

TruthComparison compareWithTruth(const VoxelModel& carved, const VoxelModel& truth, const std::optional<Eigen::Vector3d>& keepAt) {
  TruthComparison c;
  c.classes = evaluateCarving(carved, truth);
  auto navigateOne = [&keepAt](const VoxelModel& m, ClassScheme scheme) {
    NavigableSpace nav;
    nav.setInputGrid(m, scheme);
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
  ns.setInputGrid(carved, ClassScheme::Carved);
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

double defaultCutHeight(const VoxelModel& carved) {
  const GridGeometry& g = carved.geometry();
  std::vector<std::size_t> floorsAt(static_cast<std::size_t>(std::max(g.dims.z(), 0)), 0);
  for (int z = 0; z + 1 < g.dims.z(); ++z) {
    for (int y = 0; y < g.dims.y(); ++y) {
      for (int x = 0; x < g.dims.x(); ++x) {
        const std::uint8_t v = carved.at(x, y, z), above = carved.at(x, y, z + 1);
        floorsAt[static_cast<std::size_t>(z)] +=
            (v == kCarvedHard || v == kInferredHard) && (above == kTransparent || above == kInferredTransparent);
      }
    }
  }
  const auto most = std::max_element(floorsAt.begin(), floorsAt.end());
  if (most == floorsAt.end() || *most == 0) return std::numeric_limits<double>::quiet_NaN();
  return g.origin.z() + static_cast<double>(most - floorsAt.begin() + 1) * g.voxelSize + kCutAboveFloor;
}

std::vector<NamedImage> carvedPictures(const VoxelModel& carved, double cutZ) {
  const GridGeometry& g = carved.geometry();
  if (!std::isfinite(cutZ)) cutZ = defaultCutHeight(carved);
  // Each picture draws one derived air/hard model, coloured by class through a label grid.
  VoxelModel shown(g, kAir);
  DenseGrid<std::uint32_t> labels(g, 0u);
  VoxelColouring colours;
  colours.labels = &labels;
  // Inferred classes (carving/scan_evidence.h) in a warm tint of their observed colour.
  const Rgb inferredHard{214, 160, 92}, inferredTransparent{238, 204, 150};
  colours.labelColours = {{1, kHardGrey}, {2, kTransparentBlue}, {3, kUnknownSlate}, {4, inferredHard}, {5, inferredTransparent}};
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
  std::vector<NamedImage> out;
  for (const Picture& p : pictures) {
    colours.labelNames.clear();
    if (p.hard) colours.labelNames[1] = "hard";
    if (p.transparent) colours.labelNames[2] = "transparent";
    if (p.unknown) colours.labelNames[3] = "unknown";
    bool anyInferredHard = false, anyInferredTransparent = false;
    for (std::size_t i = 0; i < carved.size(); ++i) {
      const std::uint8_t v = carved[i];
      const bool hard = v == kCarvedHard || v == kInferredHard, transparent = v == kTransparent || v == kInferredTransparent;
      const bool on = (p.hard && hard) || (p.transparent && transparent) || (p.unknown && v == kUnknown);
      shown[i] = on ? kHard : kAir;
      std::uint32_t label = 0;
      if (on) label = v == kCarvedHard ? 1u : v == kTransparent ? 2u : v == kUnknown ? 3u : v == kInferredHard ? 4u : 5u;
      labels[i] = label;
      anyInferredHard = anyInferredHard || label == 4;
      anyInferredTransparent = anyInferredTransparent || label == 5;
    }
    if (anyInferredHard) colours.labelNames[4] = "inferred hard";
    if (anyInferredTransparent) colours.labelNames[5] = "inferred transparent";
    ObliqueView view;
    view.title = p.title;
    if (std::isfinite(cutZ)) view.maxZ = cutZ;
    out.push_back({p.name, renderOblique(shown, ClassScheme::Model, view, colours)});
  }
  return out;
}

}  // namespace voxnav::pipeline
