#pragma once
/// \file scene.h
/// \brief 3D scenes for viewers (glTF through io/gltf.h, the page of `voxnav view`): a model's
///        surface, the navigable floor coloured by distance or nearest exit, routes, exits,
///        stations and scan points, each a node of its own layer (src/scene.cpp).
///
/// The builders take plain data (voxels, values, polylines), so a scene can be made from a run
/// in memory (navigationScene) or from the files a run wrote (the app's `voxnav export`).
/// Surfaces are merged coplanar faces (core/merged_surface.h): tens of thousands of triangles for
/// the apartment rather than two per voxel face.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <voxnav/core/grid_geometry.h>
#include <voxnav/core/scene.h>
#include <voxnav/core/voxel_class.h>
#include <voxnav/pipeline/navigate.h>
#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/sensor/scan_result.h>

namespace voxnav::pipeline {

struct SceneOptions {
  int distanceBands = 20;            ///< colour bands of the distance floor (merged faces need equal colours)
  std::size_t scanPointBudget = 300000;  ///< at most this many scan points in all (every k-th point of each scan)
  double routeWidth = 0.0;           ///< m; 0: 1.2 voxels
  double markerSize = 0.0;           ///< m; 0: 0.3 m or 4 voxels, whichever is larger
};

/// The model's surface: layer "model" (hard voxels; a carved model's observed and inferred hard
/// voxels) in light grey, and for a carved model layer "unknown", the boundary of the unknown
/// voxels, translucent. Returns the number of triangles added.
std::size_t addModelSurface(Scene& scene, const VoxelModel& model, ClassScheme scheme);

/// The navigable floor (hard floor voxels; their top faces, lifted by a twentieth of a voxel over
/// the model's surface) in layer "floor", coloured by distance to the nearest exit in
/// `bands` equal bands of the Turbo map from 0 to the largest finite distance, unlit; the legend
/// goes to scene.legends. Voxels without a finite distance are mid grey.
void addDistanceFloor(Scene& scene, const GridGeometry& g, const std::vector<Eigen::Vector3i>& floor,
                      const std::vector<float>& distance, int bands);

/// Where a viewer first cuts the scene: 1.2 m above the top of the highest floor level holding at
/// least 15 % of `floor` (the top storey), so that its rooms show from above; NaN without floor.
/// addDistanceFloor() stores it in the scene's extras as "default_cut_m".
[[nodiscard]] double topStoreyCut(const GridGeometry& g, const std::vector<Eigen::Vector3i>& floor);

/// The same floor in layer "floor-exits", coloured by nearest exit (the categorical palette,
/// exit k as label k + 1; a negative exit is mid grey), with a categorical legend.
void addNearestExitFloor(Scene& scene, const GridGeometry& g, const std::vector<Eigen::Vector3i>& floor,
                         const std::vector<int>& exit, const std::vector<std::string>& exitNames);

/// Routes (polylines at standing height, m) as thin square tubes lifted by `width`, one node
/// each ("route k"), layer "routes".
void addRoutes(Scene& scene, const std::vector<std::vector<Eigen::Vector3d>>& routes, double width);

/// Named markers (octahedra of `size` m standing on their point) in `layer`, one node each, with
/// the name and position (voxnav world) in the node's extras.
void addMarkers(Scene& scene, const std::string& layer, const std::vector<std::pair<std::string, Eigen::Vector3d>>& markers,
                double size, Rgb colour);

/// Scan returns as points, layer "scans", one node per scan, coloured by height; every k-th
/// return so that all scans together hold at most `budget` points (k stated in the extras).
void addScanPoints(Scene& scene, const std::vector<const ScanCloud*>& scans, std::size_t budget);

/// The grid's geometry in the scene's extras (origin, voxel size, dims), for viewers that map a
/// picked point back to voxels.
void addGridExtras(Scene& scene, const GridGeometry& g);

/// The floor voxels of a run's field with their distances and nearest exits (for the builders).
struct FloorValues {
  std::vector<Eigen::Vector3i> floor;
  std::vector<float> distance;
  std::vector<int> exit;  ///< exit index, -1 where none is reached
};
[[nodiscard]] FloorValues floorValues(const DistanceFieldResult& field);

/// What a navigation adds to a scene, from plain data (a run in memory or the files it wrote):
/// the floor by distance (options.distanceBands) and by nearest exit, the routes (polylines at
/// standing height) and the exits as markers named "exit NAME" standing on the floor voxels they
/// snapped to.
void addNavigation(Scene& scene, const GridGeometry& g, const FloorValues& floor, const std::vector<std::string>& exitNames,
                   const std::vector<Eigen::Vector3i>& exitVoxels, const std::vector<std::vector<Eigen::Vector3d>>& routes,
                   const SceneOptions& options = {});

/// Scanner stations as markers named "station NAME" (layer "stations").
void addStations(Scene& scene, const std::vector<Station>& stations);

/// The whole scene of a navigation on its model: the surface, the floor by distance and by
/// nearest exit, the reached routes (descent polylines), the exits. Without a field, the surface.
[[nodiscard]] Scene navigationScene(const VoxelModel& model, ClassScheme scheme, const DistanceFieldResult* field,
                                    const std::vector<Route>& routes, const SceneOptions& options = {});


}  // namespace voxnav::pipeline
