#pragma once
/// \file navigation_job.h
/// \brief The navigation job of `voxnav navigate` and the demos: pipeline::navigate() (navigable
///        space, distance field, routes) and its pictures, written as files, and the JSON summary.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <voxnav/io/routes_file.h>
#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/navigation/routes.h>
#include <voxnav/pipeline/navigate.h>

#include "cli.h"

namespace voxnav::cli {

/// The navigation settings (pipeline/navigate.h) plus what the app does with the results.
struct NavigationOptions : pipeline::NavigationSettings {
  bool pictures = true;
  std::string prefix;  ///< file name prefix inside the output directory
  std::optional<io::GeoReference> georef;  ///< routes.geojson in a projected system (--georef, --epsg)
  std::string modelPath;  ///< the model's file, recorded in navigation.json for `voxnav export` / `view` ("" when none)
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

/// Runs pipeline::navigate() on `model`, writes its files and (with o.pictures) its pictures into
/// `outDir`, and summarises it. With `ctx`, its steps show on a terminal (StepProgress).
[[nodiscard]] NavigationOutcome runNavigation(const VoxelModel& model, ClassScheme scheme, const NavigationOptions& o,
                                              const std::string& outDir, const Context* ctx = nullptr);

/// navigation.json, the folder's manifest: the model's file (absolute), the prefix, metric, snap
/// distance and actor, the exits (name, snapped floor voxel, position) and the reached routes'
/// descent polylines (m, local frame): what `voxnav export` and `voxnav view` read with the
/// .nrrd files beside it (docs/formats.md).
[[nodiscard]] nlohmann::json navigationManifest(const NavigationOptions& o, const DistanceFieldResult& field,
                                                const std::vector<Route>& routes);

/// The reached routes and the exits as the plain data io writes as GeoJSON and CSV
/// (io/routes_file.h). With `reliability` (one per route), each route also carries how much of it
/// borders unknown space.
[[nodiscard]] io::RoutesData routesData(const std::vector<Route>& routes, const DistanceFieldResult& field,
                                        const std::vector<RouteReliability>* reliability = nullptr);

}  // namespace voxnav::cli
