#pragma once
/// \file navigation_job.h
/// \brief The navigation pipeline of `voxnav navigate` and `voxnav demo`: navigable space,
///        distance field, routes, their files and pictures, and a summary.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <voxnav/io/routes_file.h>
#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/navigation/routes.h>

namespace voxnav::cli {

struct NavigationOptions {
  Actor actor = Actor::pedestrian();
  NavigableSpace::Mode mode = NavigableSpace::Mode::Actor;
  Connectivity connectivity = Connectivity::Face6;
  std::string keep = "largest";  ///< largest | seed | all
  Eigen::Vector3d seedPoint{0, 0, 0};
  double minArea = 1.0;  ///< keep = all: m^2
  DistanceMetric metric = DistanceMetric::Chamfer345;
  double snap = 1.0;
  std::vector<ExitPoint> exits;
  std::vector<Eigen::Vector3d> from;
  std::size_t randomSources = 0;
  std::uint64_t seed = 1;
  bool pictures = true;
  std::string prefix;  ///< file name prefix inside the output directory
};

struct NavigationOutcome {
  std::shared_ptr<NavigableSpaceResult> space;
  std::shared_ptr<DistanceFieldResult> field;
  std::vector<Route> routes;
  /// Carved models only (else empty): per route, its descent voxels that border unknown space.
  std::vector<RouteReliability> reliability;
  std::vector<std::string> files;     ///< written, relative to the output directory
  std::vector<std::string> pictures;  ///< written PNGs, relative to the output directory
  nlohmann::json summary;
};

/// Runs the pipeline on `model` and writes its outputs into `outDir`.
[[nodiscard]] NavigationOutcome runNavigation(const VoxelModel& model, ClassScheme scheme, const NavigationOptions& o,
                                              const std::string& outDir);

/// The reached routes and the exits as the plain data io writes as GeoJSON and CSV
/// (io/routes_file.h). With `reliability` (one per route), each route also carries how much of it
/// borders unknown space.
[[nodiscard]] io::RoutesData routesData(const std::vector<Route>& routes, const DistanceFieldResult& field,
                                        const std::vector<RouteReliability>* reliability = nullptr);

}  // namespace voxnav::cli
