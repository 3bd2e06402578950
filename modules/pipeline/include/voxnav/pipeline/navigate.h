#pragma once
/// \file navigate.h
/// \brief "Navigate a model", the workflow of `voxnav navigate` and the demos: navigable space ->
///        distance field to the exits -> routes, then (separately) the pictures of the paper's
///        Figs. 1-3 as images. No files: the caller writes what it wants (through io).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/navigation/routes.h>
#include <voxnav/core/image.h>

namespace voxnav::pipeline {

/// Which layer components NavigableSpace keeps.
enum class KeepComponents {
  Exits,       ///< every one holding an exit (keepContaining the exits; default): a house, not its roof
  Largest,     ///< the largest (keepLargest)
  Containing,  ///< the one holding NavigationSettings::seedPoint (keepContaining)
  AllAbove     ///< every one of at least NavigationSettings::minArea (keepAllAbove)
};

/// The most random route sources navigate() draws (NavigationSettings::randomSources). A picture
/// shows a few dozen routes; each holds its descent and smoothed polylines (tens of KB in a
/// building), so 10,000 are seconds of descents and a few hundred MB, a bound on what a typo costs.
inline constexpr std::size_t kMaxRandomSources = 10000;

/// Everything navigate() needs besides the model. Lengths in metres, world frame.
struct NavigationSettings {
  Actor actor = Actor::pedestrian();
  NavigableSpace::Mode mode = NavigableSpace::Mode::Actor;
  Connectivity connectivity = Connectivity::Face6;
  KeepComponents keep = KeepComponents::Exits;
  Eigen::Vector3d seedPoint{0, 0, 0};  ///< KeepComponents::Containing (m)
  double minArea = 1.0;                ///< KeepComponents::AllAbove (m^2)
  DistanceMetric metric = DistanceMetric::Chamfer345;
  double snap = 1.0;                   ///< how far (m) exits and route sources may snap to the floor
  std::vector<ExitPoint> exits;
  std::vector<Eigen::Vector3d> from;   ///< route sources (m)
  std::size_t randomSources = 0;       ///< plus this many random navigable floor voxels (<= kMaxRandomSources) ...
  std::uint64_t seed = 1;              ///< ... drawn with this seed
};

/// What navigate() found. The results are shared so that later steps (a second field on the same
/// space, the pictures) can hold them.
struct NavigationRun {
  std::shared_ptr<NavigableSpaceResult> space;
  std::shared_ptr<DistanceFieldResult> field;
  std::vector<Route> routes;  ///< from the sources `from`, then the random ones, in that order
  /// Carved models only (else empty): per route, its descent voxels that border unknown space.
  std::vector<RouteReliability> reliability;
  double routesSeconds = 0.0;  ///< planning the routes (and their reliability)
};

/// Runs the navigation of `model` (classes in `scheme`) with `s`. Throws what the operators throw
/// (std::invalid_argument for bad settings or an exit that snaps to no navigable floor).
[[nodiscard]] NavigationRun navigate(const VoxelModel& model, ClassScheme scheme, const NavigationSettings& s);

/// One picture and the file name it is meant for (no directory, no prefix), e.g.
/// "routes_storey1.png".
struct NamedImage {
  std::string name;
  Image image;
};

/// The navigation pictures of `run`: per storey (a cut 1.2 m above each storey's floor, or one
/// uncut view when the space has no storey) oblique cut-aways of the navigable floor
/// ("navigable"), the distance field ("distance") and the smoothed routes ("routes"), named
/// `<kind>_storey<k>.png` (`<kind>.png` with one storey); then plan cuts of the distance field
/// with the routes ("distance_plan<k>.png"). Each storey's picture shows only its own markers and
/// route pieces. Rendered in parallel (renderPanels).
[[nodiscard]] std::vector<NamedImage> navigationPictures(const VoxelModel& model, ClassScheme scheme, const NavigationRun& run);

}  // namespace voxnav::pipeline
