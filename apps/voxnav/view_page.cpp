/// \file view_page.cpp
/// \brief The page of `voxnav view`: files from the program (embedded), three.js from Debian.
///
/// Browsers refuse to fetch files beside a page opened from file://, so nothing is fetched: the
/// scene and the navigation data travel as base64 strings in scene-data.js, a classic script like
/// three.js and its loaders (module scripts from file:// are refused too).

#include "view_page.h"

#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include <voxnav/core/errors.h>
#include <voxnav/io/gltf.h>
#include <voxnav/io/text_file.h>
#include <voxnav/navigation/navigable_space.h>

#include "embedded_datasets.h"

namespace voxnav::cli {

namespace {

std::string base64(const void* data, std::size_t n) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += {kAlphabet[(v >> 18) & 63], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], kAlphabet[v & 63]};
  }
  if (i + 1 == n) {
    const unsigned v = p[i] << 16;
    out += {kAlphabet[(v >> 18) & 63], kAlphabet[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == n) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8);
    out += {kAlphabet[(v >> 18) & 63], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], '='};
  }
  return out;
}

nlohmann::json navigationJson(const ViewNavigation& n) {
  const GridGeometry& g = n.geometry;
  nlohmann::json moves = nlohmann::json::array();
  for (const MoveSet::Move& m : MoveSet::of(n.metric).moves) {
    nlohmann::json crossed = nlohmann::json::array();
    for (const Eigen::Vector3i& c : m.crossed) crossed.push_back({c.x(), c.y(), c.z()});
    moves.push_back({m.d.x(), m.d.y(), m.d.z(), crossed});
  }
  nlohmann::json exitVoxels = nlohmann::json::array();
  for (const Eigen::Vector3i& v : n.exitVoxels) exitVoxels.push_back({v.x(), v.y(), v.z()});
  return {{"dims", {g.dims.x(), g.dims.y(), g.dims.z()}},
          {"origin", {g.origin.x(), g.origin.y(), g.origin.z()}},
          {"voxel", g.voxelSize},
          {"metric", distanceMetricName(n.metric)},
          {"snap_m", n.snap},
          {"exits", n.exits},
          {"exit_voxels", exitVoxels},
          {"moves", moves},
          {"index", base64(n.index.data(), n.index.size() * sizeof(std::uint32_t))},
          {"distance", base64(n.distance.data(), n.distance.size() * sizeof(float))},
          {"kind", base64(n.kind.data(), n.kind.size())}};
}

}  // namespace

ViewNavigation viewNavigation(const DistanceFieldResult& field, double snap) {
  ViewNavigation n;
  const GridGeometry& g = field.geometry;
  n.geometry = g;
  n.metric = field.metric;
  n.snap = snap;
  for (const ExitPoint& e : field.exits) n.exits.push_back(e.name);
  n.exitVoxels = field.exitVoxels;
  // Linear index order is z-major: gather per column, then sort.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> order;  // (linear index, space index)
  order.reserve(field.space.voxelCount());
  for (int y = 0; y < g.dims.y(); ++y) {
    for (int x = 0; x < g.dims.x(); ++x) {
      for (std::uint32_t k = field.space.columnBegin(x, y); k < field.space.columnEnd(x, y); ++k) {
        const auto& run = field.space.runs()[k];
        for (int z = run.z0; z < run.z1; ++z) {
          order.emplace_back(static_cast<std::uint32_t>(g.index(x, y, z)), run.first + static_cast<std::uint32_t>(z - run.z0));
        }
      }
    }
  }
  std::sort(order.begin(), order.end());
  for (const auto& [linear, i] : order) {
    n.index.push_back(linear);
    n.distance.push_back(field.distance[i]);
    n.kind.push_back(field.kind[i]);
  }
  return n;
}

std::string threeJsDirectory() {
  if (const char* dir = std::getenv("VOXNAV_THREE_DIR"); dir != nullptr && *dir != '\0') return dir;
  return "/usr/share/javascript/three";
}

std::vector<std::string> writeViewPage(const std::string& dir, const std::string& title, const Scene& scene,
                                       const ViewNavigation* nav) {
  namespace fs = std::filesystem;
  const fs::path three = threeJsDirectory();
  const std::pair<fs::path, std::string> libraries[] = {{three / "build/three.min.js", "three.min.js"},
                                                        {three / "examples/js/loaders/GLTFLoader.js", "GLTFLoader.js"},
                                                        {three / "examples/js/controls/OrbitControls.js", "OrbitControls.js"}};
  for (const auto& [from, name] : libraries) {
    if (!fs::is_regular_file(from)) {
      throw InputError(from.string(), "three.js is not installed: the page needs Debian's libjs-three (apt install libjs-three), "
                                      "or VOXNAV_THREE_DIR naming a three.js r111 folder with build/ and examples/js/");
    }
  }
  fs::create_directories(dir);
  std::vector<std::string> files;
  for (const auto& [from, name] : libraries) {
    io::writeTextFile((fs::path(dir) / name).string(), io::readTextFile(from.string()));
    files.push_back(name);
  }
  for (const char* name : {"index.html", "voxnav-view.js"}) {
    const std::optional<std::string> text = embeddedFile(std::string("view/") + name);
    if (!text) throw std::logic_error(std::string("writeViewPage: the program holds no view/") + name);
    io::writeTextFile((fs::path(dir) / name).string(), *text);
    files.emplace_back(name);
  }
  const std::vector<std::uint8_t> glb = io::encodeGlb(scene);
  io::writeTextFile((fs::path(dir) / "scene.glb").string(), std::string(glb.begin(), glb.end()));
  files.emplace_back("scene.glb");
  nlohmann::json data = {{"title", title}, {"glb", base64(glb.data(), glb.size())}, {"nav", nullptr}};
  if (nav != nullptr) data["nav"] = navigationJson(*nav);
  io::writeTextFile((fs::path(dir) / "scene-data.js").string(),
                    "// Written by voxnav view: the scene (.glb) and the navigation data, as base64.\nwindow.VOXNAV_DATA = " +
                        data.dump() + ";\n");
  files.emplace_back("scene-data.js");
  return files;
}

}  // namespace voxnav::cli
