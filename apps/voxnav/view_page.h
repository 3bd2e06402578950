#pragma once
/// \file view_page.h
/// \brief The interactive page of `voxnav view` (and of the demos): index.html, our script, the
///        scene as .glb and as base64 in scene-data.js, three.js from Debian's libjs-three.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/core/grid_geometry.h>
#include <voxnav/core/scene.h>
#include <voxnav/navigation/distance_field.h>

namespace voxnav::cli {

/// What the page needs to find routes itself (the descent of navigation/routes.h): the navigable
/// space (floor and layer voxels, by linear index x + nx (y + ny z), in any order: the page's
/// encoding orders them by column), their distances
/// (+inf where no exit is reached), their kind (NavLabel), the field's moves and snap distance,
/// and the exits with their floor voxels.
struct ViewNavigation {
  GridGeometry geometry;
  std::vector<std::uint32_t> index;
  std::vector<float> distance;
  std::vector<std::uint8_t> kind;
  DistanceMetric metric = DistanceMetric::Chamfer345;
  double snap = 1.0;
  std::vector<std::string> exits;
  std::vector<Eigen::Vector3i> exitVoxels;
};

/// From a field in memory.
[[nodiscard]] ViewNavigation viewNavigation(const DistanceFieldResult& field, double snap);

/// Where Debian's libjs-three keeps three.js ($VOXNAV_THREE_DIR overrides it, for other systems).
[[nodiscard]] std::string threeJsDirectory();

/// Whether threeJsDirectory() holds the three files the page copies.
[[nodiscard]] bool threeJsInstalled();

/// Writes the page into `dir` (created when missing): index.html, voxnav-view.js, scene-data.js,
/// scene.glb, three.min.js, GLTFLoader.js, OrbitControls.js. Throws InputError when three.js is
/// not installed (naming the package). Returns the files written, relative to `dir`.
std::vector<std::string> writeViewPage(const std::string& dir, const std::string& title, const Scene& scene,
                                       const ViewNavigation* nav);

}  // namespace voxnav::cli
