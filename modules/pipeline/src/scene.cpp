// 3D scenes of models and navigation runs, for glTF and the view page.
//
// Surfaces are merged coplanar voxel faces (core/merged_surface.h). The floor is the top faces of
// the navigable floor voxels merged per colour band, so its triangle count follows the band
// regions, not the voxels; it is lifted by a twentieth of a voxel so that it does not fight the
// model's coincident top faces in a depth buffer. Routes are square tubes (WebGL draws lines one
// pixel wide, too thin to see); markers are octahedra.

#include <voxnav/pipeline/scene.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <voxnav/core/format.h>
#include <voxnav/core/merged_surface.h>
#include <voxnav/pipeline/carving_study.h>
#include <voxnav/render/colouring.h>

namespace voxnav::pipeline {

namespace {

constexpr Rgb kHardGrey{205, 205, 200};
constexpr Rgb kUnknownGrey{150, 150, 170};
constexpr Rgb kNoValue{128, 128, 128};
constexpr Rgb kWhite{255, 255, 255};
constexpr double kFloorLift = 0.05;       // voxels: the floor above the model's coincident top faces
constexpr std::size_t kStoreyShare = 15;  // % of the floor voxels a height needs to count as a storey

void fillMesh(SceneNode& node, const TriangleMesh& mesh, const std::vector<Rgb>* colours) {
  node.positions = mesh.vertices;
  node.indices.reserve(mesh.triangles.size() * 3);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    node.indices.insert(node.indices.end(), {static_cast<std::uint32_t>(t.x()), static_cast<std::uint32_t>(t.y()),
                                             static_cast<std::uint32_t>(t.z())});
  }
  if (colours != nullptr) node.colours = *colours;
}

// The floor's top faces with a label per voxel, as one unlit node with per-vertex colours.
void addLabelledFloor(Scene& scene, const GridGeometry& g, const std::string& name, const std::string& layer,
                      const std::vector<LabelledVoxel>& cells, const std::vector<Rgb>& colourOfLabel) {
  const std::vector<VoxelQuad> quads = mergedTopQuads(g.dims, cells);
  std::vector<std::uint32_t> labels;
  TriangleMesh mesh = quadsToMesh(g, quads, /*shareVertices=*/false, &labels);
  const float lift = static_cast<float>(kFloorLift * g.voxelSize);
  for (Eigen::Vector3f& v : mesh.vertices) v.z() += lift;
  std::vector<Rgb> colours(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) colours[i] = colourOfLabel[labels[i]];
  SceneNode& node = scene.add(name, layer, SceneMode::Triangles);
  fillMesh(node, mesh, &colours);
  node.material.colour = kWhite;  // glTF multiplies COLOR_0 by the base colour
  node.material.unlit = true;
  node.extras.emplace_back("voxels", static_cast<double>(cells.size()));
}

}  // namespace

double topStoreyCut(const GridGeometry& g, const std::vector<Eigen::Vector3i>& floor) {
  if (floor.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<std::size_t> perLayer(static_cast<std::size_t>(std::max(1, g.dims.z())), 0);
  for (const Eigen::Vector3i& v : floor) {
    if (v.z() >= 0 && v.z() < g.dims.z()) ++perLayer[static_cast<std::size_t>(v.z())];
  }
  for (int z = g.dims.z() - 1; z >= 0; --z) {
    if (perLayer[static_cast<std::size_t>(z)] * 100 >= floor.size() * kStoreyShare) {
      return g.origin.z() + (z + 1) * g.voxelSize + kCutAboveFloor;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::size_t addModelSurface(Scene& scene, const VoxelModel& model, ClassScheme scheme) {
  const GridGeometry& g = model.geometry();
  std::size_t triangles = 0;
  const VoxelValueSet hard = scheme == ClassScheme::Model ? voxelValueSet({kHard}) : voxelValueSet({kCarvedHard, kInferredHard});
  {
    const TriangleMesh mesh = quadsToMesh(g, mergedBoundaryQuads(model, hard), /*shareVertices=*/true);
    SceneNode& node = scene.add(scheme == ClassScheme::Model ? "model (hard)" : "hard (observed and inferred)", "model",
                                SceneMode::Triangles);
    fillMesh(node, mesh, nullptr);
    node.material.colour = kHardGrey;
    node.extras.emplace_back("voxels", static_cast<double>(std::count_if(model.values().begin(), model.values().end(),
                                                                         [&](std::uint8_t v) { return hard[v]; })));
    triangles += mesh.triangles.size();
  }
  if (scheme == ClassScheme::Carved) {
    const TriangleMesh mesh = quadsToMesh(g, mergedBoundaryQuads(model, voxelValueSet({kUnknown})), /*shareVertices=*/true);
    SceneNode& node = scene.add("unknown", "unknown", SceneMode::Triangles);
    fillMesh(node, mesh, nullptr);
    node.material.colour = kUnknownGrey;
    node.material.opacity = 0.35f;
    node.material.doubleSided = true;
    node.extras.emplace_back("voxels", static_cast<double>(model.count(kUnknown)));
    triangles += mesh.triangles.size();
  }
  return triangles;
}

void addDistanceFloor(Scene& scene, const GridGeometry& g, const std::vector<Eigen::Vector3i>& floor,
                      const std::vector<float>& distance, int bands) {
  bands = std::max(1, bands);
  float top = 0.0f;
  for (float d : distance) {
    if (std::isfinite(d)) top = std::max(top, d);
  }
  const double width = top > 0.0f ? static_cast<double>(top) / bands : 1.0;
  // Label 1 = no value; band b = label b + 2.
  std::vector<Rgb> colourOf(static_cast<std::size_t>(bands) + 2, kNoValue);
  SceneLegend legend{"floor", "distance to the nearest exit", "m", {}};
  for (int b = 0; b < bands; ++b) {
    const Rgb c = mapColour(ColourMap::Turbo, (b + 0.5) / bands);
    colourOf[static_cast<std::size_t>(b) + 2] = c;
    legend.bands.push_back({b * width, (b + 1) * width, c, {}});
  }
  std::vector<LabelledVoxel> cells(floor.size());
  for (std::size_t i = 0; i < floor.size(); ++i) {
    const float d = i < distance.size() ? distance[i] : std::numeric_limits<float>::infinity();
    std::uint32_t label = 1;
    if (std::isfinite(d)) label = 2 + static_cast<std::uint32_t>(std::min(bands - 1, static_cast<int>(d / width)));
    cells[i] = {floor[i], label};
  }
  addLabelledFloor(scene, g, "navigable floor by distance to the nearest exit", "floor", cells, colourOf);
  scene.legends.push_back(std::move(legend));
  if (const double cut = topStoreyCut(g, floor); std::isfinite(cut)) scene.extras.emplace_back("default_cut_m", cut);
}

void addNearestExitFloor(Scene& scene, const GridGeometry& g, const std::vector<Eigen::Vector3i>& floor,
                         const std::vector<int>& exit, const std::vector<std::string>& exitNames) {
  std::vector<Rgb> colourOf(exitNames.size() + 2, kNoValue);
  SceneLegend legend{"floor-exits", "nearest exit", "", {}};
  for (std::size_t e = 0; e < exitNames.size(); ++e) {
    colourOf[e + 2] = paletteColour(static_cast<std::uint32_t>(e) + 1);
    legend.bands.push_back({static_cast<double>(e), static_cast<double>(e + 1), colourOf[e + 2], exitNames[e]});
  }
  std::vector<LabelledVoxel> cells(floor.size());
  for (std::size_t i = 0; i < floor.size(); ++i) {
    const int e = i < exit.size() ? exit[i] : -1;
    cells[i] = {floor[i], e >= 0 && static_cast<std::size_t>(e) < exitNames.size() ? static_cast<std::uint32_t>(e) + 2 : 1u};
  }
  addLabelledFloor(scene, g, "navigable floor by nearest exit", "floor-exits", cells, colourOf);
  scene.legends.push_back(std::move(legend));
}

void addRoutes(Scene& scene, const std::vector<std::vector<Eigen::Vector3d>>& routes, double width) {
  const float h = static_cast<float>(0.5 * width);
  for (std::size_t r = 0; r < routes.size(); ++r) {
    const std::vector<Eigen::Vector3d>& line = routes[r];
    if (line.size() < 2) continue;
    SceneNode& node = scene.add("route " + std::to_string(r + 1), "routes", SceneMode::Triangles);
    node.material.colour = Rgb{230, 30, 60};
    node.material.unlit = true;
    double length = 0.0;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      const Eigen::Vector3f a = line[i].cast<float>() + Eigen::Vector3f(0, 0, 2 * h);
      const Eigen::Vector3f b = line[i + 1].cast<float>() + Eigen::Vector3f(0, 0, 2 * h);
      length += (line[i + 1] - line[i]).norm();
      Eigen::Vector3f dir = b - a;
      if (dir.norm() < 1e-6f) continue;
      dir.normalize();
      Eigen::Vector3f side = dir.cross(Eigen::Vector3f::UnitZ());
      if (side.norm() < 1e-3f) side = Eigen::Vector3f::UnitX();
      side = side.normalized() * h;
      const Eigen::Vector3f up = side.cross(dir).normalized() * h;
      // A square prism: 4 corners at each end, 4 side faces (8 triangles), ends open.
      const auto base = static_cast<std::uint32_t>(node.positions.size());
      const Eigen::Vector3f ring[4] = {side + up, -side + up, -side - up, side - up};
      for (const Eigen::Vector3f& c : ring) node.positions.push_back(a + c);
      for (const Eigen::Vector3f& c : ring) node.positions.push_back(b + c);
      for (std::uint32_t k = 0; k < 4; ++k) {
        const std::uint32_t k1 = (k + 1) % 4;
        node.indices.insert(node.indices.end(), {base + k, base + 4 + k, base + 4 + k1, base + k, base + 4 + k1, base + k1});
      }
    }
    node.material.doubleSided = true;
    node.extras.emplace_back("length_m", length);
    node.extras.emplace_back("start", std::vector<double>{line.front().x(), line.front().y(), line.front().z()});
  }
}

void addMarkers(Scene& scene, const std::string& layer, const std::vector<std::pair<std::string, Eigen::Vector3d>>& markers,
                double size, Rgb colour) {
  const float r = static_cast<float>(0.5 * size);
  for (const auto& [name, p] : markers) {
    SceneNode& node = scene.add(name, layer, SceneMode::Triangles);
    node.material.colour = colour;
    const Eigen::Vector3f c = p.cast<float>() + Eigen::Vector3f(0, 0, r);
    node.positions = {c + Eigen::Vector3f(r, 0, 0), c + Eigen::Vector3f(0, r, 0), c + Eigen::Vector3f(-r, 0, 0),
                      c + Eigen::Vector3f(0, -r, 0), c + Eigen::Vector3f(0, 0, r), c + Eigen::Vector3f(0, 0, -r)};
    // Counter-clockwise seen from outside: the top four faces around +z, the bottom four around -z.
    node.indices = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4, 1, 0, 5, 2, 1, 5, 3, 2, 5, 0, 3, 5};
    node.extras.emplace_back("name", name);
    node.extras.emplace_back("position", std::vector<double>{p.x(), p.y(), p.z()});
  }
}

void addScanPoints(Scene& scene, const std::vector<const ScanCloud*>& scans, std::size_t budget) {
  std::size_t total = 0;
  for (const ScanCloud* s : scans) total += s->points.size();
  if (total == 0 || budget == 0) return;
  const std::size_t step = std::max<std::size_t>(1, (total + budget - 1) / budget);
  float zLo = std::numeric_limits<float>::infinity(), zHi = -zLo;
  for (const ScanCloud* s : scans) {
    for (const Eigen::Vector3f& p : s->points) {
      zLo = std::min(zLo, p.z());
      zHi = std::max(zHi, p.z());
    }
  }
  const float span = std::max(1e-3f, zHi - zLo);
  for (const ScanCloud* s : scans) {
    SceneNode& node = scene.add("scan " + s->name, "scans", SceneMode::Points);
    node.material.colour = kWhite;
    node.material.unlit = true;
    for (std::size_t i = 0; i < s->points.size(); i += step) {
      const Eigen::Vector3f& p = s->points[i];
      node.positions.push_back(p);
      node.colours.push_back(mapColour(ColourMap::Viridis, (p.z() - zLo) / span));
    }
    node.extras.emplace_back("every_kth_return", static_cast<double>(step));
    node.extras.emplace_back("returns", static_cast<double>(s->points.size()));
    node.extras.emplace_back("station", std::vector<double>{s->pose.position.x(), s->pose.position.y(), s->pose.position.z()});
  }
}

void addGridExtras(Scene& scene, const GridGeometry& g) {
  scene.extras.emplace_back("grid_origin_m", std::vector<double>{g.origin.x(), g.origin.y(), g.origin.z()});
  scene.extras.emplace_back("voxel_size_m", g.voxelSize);
  scene.extras.emplace_back("grid_dims", std::vector<double>{static_cast<double>(g.dims.x()), static_cast<double>(g.dims.y()),
                                                             static_cast<double>(g.dims.z())});
}

FloorValues floorValues(const DistanceFieldResult& field) {
  FloorValues v;
  const GridGeometry& g = field.geometry;
  for (int y = 0; y < g.dims.y(); ++y) {
    for (int x = 0; x < g.dims.x(); ++x) {
      for (std::uint32_t k = field.space.columnBegin(x, y); k < field.space.columnEnd(x, y); ++k) {
        const auto& run = field.space.runs()[k];
        for (int z = run.z0; z < run.z1; ++z) {
          const std::uint32_t i = run.first + static_cast<std::uint32_t>(z - run.z0);
          if (field.kind[i] != static_cast<std::uint8_t>(NavLabel::Floor)) continue;
          v.floor.emplace_back(x, y, z);
          v.distance.push_back(field.distance[i]);
          v.exit.push_back(field.nearestExit[i] == kNoExit ? -1 : static_cast<int>(field.nearestExit[i]));
        }
      }
    }
  }
  return v;
}

void addNavigation(Scene& scene, const GridGeometry& g, const FloorValues& floor, const std::vector<std::string>& exitNames,
                   const std::vector<Eigen::Vector3i>& exitVoxels, const std::vector<std::vector<Eigen::Vector3d>>& routes,
                   const SceneOptions& o) {
  addDistanceFloor(scene, g, floor.floor, floor.distance, o.distanceBands);
  addNearestExitFloor(scene, g, floor.floor, floor.exit, exitNames);
  addRoutes(scene, routes, o.routeWidth > 0 ? o.routeWidth : 1.2 * g.voxelSize);
  std::vector<std::pair<std::string, Eigen::Vector3d>> exits;
  for (std::size_t e = 0; e < exitNames.size() && e < exitVoxels.size(); ++e) {
    const Eigen::Vector3d c = g.center(exitVoxels[e]);
    exits.emplace_back("exit " + exitNames[e], Eigen::Vector3d(c.x(), c.y(), c.z() + 0.5 * g.voxelSize));
  }
  addMarkers(scene, "exits", exits, o.markerSize > 0 ? o.markerSize : std::max(0.3, 4 * g.voxelSize), Rgb{20, 160, 60});
}

void addStations(Scene& scene, const std::vector<Station>& stations) {
  std::vector<std::pair<std::string, Eigen::Vector3d>> markers;
  for (const Station& s : stations) markers.emplace_back("station " + s.name, s.pose.position);
  addMarkers(scene, "stations", markers, 0.25, Rgb{40, 90, 220});
}

Scene navigationScene(const VoxelModel& model, ClassScheme scheme, const DistanceFieldResult* field,
                      const std::vector<Route>& routes, const SceneOptions& o) {
  Scene scene;
  const GridGeometry& g = model.geometry();
  addGridExtras(scene, g);
  addModelSurface(scene, model, scheme);
  if (field != nullptr) {
    std::vector<std::string> names;
    for (const ExitPoint& e : field->exits) names.push_back(e.name);
    std::vector<std::vector<Eigen::Vector3d>> lines;
    for (const Route& r : routes) {
      if (r.reached) lines.push_back(r.points);
    }
    addNavigation(scene, g, floorValues(*field), names, field->exitVoxels, lines, o);
  }
  return scene;
}

}  // namespace voxnav::pipeline
