#pragma once
/// \file scene.h
/// \brief A 3D scene as plain data: named nodes of triangles, lines or points with materials and
///        metadata, for viewers (io/gltf.h writes it as glTF 2.0; pipeline/scene.h builds it).
///
/// Positions are voxnav's world frame (metres, z up); the writer converts to the file format's
/// frame. Colours are sRGB bytes as everywhere in voxnav (core/image.h); glTF's linear factors
/// are the writer's business.

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include <voxnav/core/image.h>

namespace voxnav {

/// One value of a node's or the scene's metadata (glTF `extras`).
using SceneValue = std::variant<std::string, double, std::vector<double>>;
using SceneExtras = std::vector<std::pair<std::string, SceneValue>>;

/// How a node's vertices are drawn.
enum class SceneMode { Triangles, Lines, Points };

struct SceneMaterial {
  Rgb colour{200, 200, 200};  ///< the base colour; a node with per-vertex colours is drawn in their product with it (white: as they are)
  float opacity = 1.0f;     ///< < 1: blended
  bool unlit = false;       ///< drawn in its own colours with no lighting (KHR_materials_unlit): colour-coded data
  bool doubleSided = false;
};

struct SceneNode {
  std::string name;   ///< shown by viewers (Blender's outliner, three.js object names)
  std::string layer;  ///< the group a viewer toggles it with: "model", "unknown", "floor", "routes", "stations", "exits", "scans"
  SceneMode mode = SceneMode::Triangles;
  std::vector<Eigen::Vector3f> positions;   ///< world (m, z up)
  std::vector<Rgb> colours;                 ///< per vertex, or empty for the material's colour
  std::vector<std::uint32_t> indices;       ///< Triangles: 3 per triangle; Lines: 2 per segment; Points: empty
  SceneMaterial material;
  SceneExtras extras;
};

/// A colour legend: what the colours of a layer mean (e.g. the floor's distance bands).
struct SceneLegend {
  std::string layer;     ///< the layer it explains
  std::string quantity;  ///< e.g. "distance to the nearest exit"
  std::string unit;      ///< e.g. "m"
  struct Band {
    double from = 0.0, to = 0.0;
    Rgb colour;
    std::string label;  ///< for categorical legends (nearest exit): the category's name
  };
  std::vector<Band> bands;
};

struct Scene {
  std::vector<SceneNode> nodes;
  std::vector<SceneLegend> legends;
  SceneExtras extras;  ///< the scene's metadata (source, grid geometry, ...)

  /// Appends a node and returns it for filling.
  SceneNode& add(std::string name, std::string layer, SceneMode mode) {
    nodes.emplace_back();
    nodes.back().name = std::move(name);
    nodes.back().layer = std::move(layer);
    nodes.back().mode = mode;
    return nodes.back();
  }
};

}  // namespace voxnav
