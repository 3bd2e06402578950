/// \file view_page.cpp
/// \brief The page of `voxnav view`: files from the program (embedded), three.js from Debian.
///
/// Browsers refuse to fetch files beside a page opened from file://, so nothing is fetched: the
/// scene and the navigation data travel as base64 strings in scene-data.js, a classic script like
/// three.js and its loaders (module scripts from file:// are refused too).

#include "view_page.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <nlohmann/json.hpp>
#include <zlib.h>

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

// zlib's deflate (RFC 1950), what the page's DecompressionStream('deflate') reads.
std::string deflated(const std::vector<std::uint8_t>& raw) {
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string out(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size, raw.data(), static_cast<uLong>(raw.size()), 6) != Z_OK) {
    throw std::runtime_error("writeViewPage: zlib could not compress the navigation data");
  }
  out.resize(size);
  return out;
}

template <typename T>
void appendArray(std::vector<std::uint8_t>& blob, const std::vector<T>& values) {
  const std::size_t at = blob.size();
  blob.resize(at + values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(blob.data() + at, values.data(), values.size() * sizeof(T));
  while (blob.size() % 4 != 0) blob.push_back(0);  // the next typed array starts 4-aligned
}

// The navigable space as column runs (the layer above the floor is tens of voxels thick, so runs
// are far smaller than one index per voxel), distances in the field's own units, the floor as bits,
// deflated: the office's 5.8 M space voxels in a few MB instead of 70.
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

  // Column-major order: (column x + nx y, z).
  const auto nx = static_cast<std::uint64_t>(g.dims.x()), nxy = nx * static_cast<std::uint64_t>(g.dims.y());
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order(n.index.size());  // (column << 32 | z, voxel)
  for (std::size_t i = 0; i < n.index.size(); ++i) {
    const std::uint64_t column = n.index[i] % nxy, z = n.index[i] / nxy;
    order[i] = {column << 32 | z, static_cast<std::uint32_t>(i)};
  }
  std::sort(order.begin(), order.end());
  std::vector<std::uint32_t> runColumn;
  std::vector<std::uint16_t> runZ0, runLength;
  std::vector<std::uint8_t> floorBits((order.size() + 7) / 8, 0);
  // Chamfer distances are integers in units of voxelSize / 3: exact as integers (the descent then
  // compares what planRoute compares); the accurate metric keeps float32 metres.
  const double unit = g.voxelSize / 3.0;
  bool integral = n.metric == DistanceMetric::Chamfer345;
  std::uint32_t largest = 0;
  for (const auto& [key, i] : order) {
    const float d = n.distance[i];
    if (!std::isfinite(d)) continue;
    const double c = std::round(d / unit);
    integral = integral && std::abs(c * unit - d) <= 1e-4 * g.voxelSize && c < 4.0e9;
    if (integral) largest = std::max(largest, static_cast<std::uint32_t>(c));
  }
  const std::string encoding = !integral ? "f32" : largest < 65535 ? "u16" : "u32";
  std::vector<std::uint16_t> d16;
  std::vector<std::uint32_t> d32;
  std::vector<float> df;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::uint64_t column = order[k].first >> 32, z = order[k].first & 0xffffffffu;
    const std::uint32_t i = order[k].second;
    if (k == 0 || runColumn.back() != column || runZ0.back() + runLength.back() != z || runLength.back() == 65535) {
      runColumn.push_back(static_cast<std::uint32_t>(column));
      runZ0.push_back(static_cast<std::uint16_t>(z));
      runLength.push_back(0);
    }
    ++runLength.back();
    if (n.kind[i] == static_cast<std::uint8_t>(NavLabel::Floor)) floorBits[k / 8] = static_cast<std::uint8_t>(floorBits[k / 8] | (1u << (k % 8)));
    const float d = n.distance[i];
    if (encoding == "f32") {
      df.push_back(d);
    } else {
      const std::uint32_t c = std::isfinite(d) ? static_cast<std::uint32_t>(std::lround(d / unit)) : 0xffffffffu;
      if (encoding == "u16") d16.push_back(std::isfinite(d) ? static_cast<std::uint16_t>(c) : 65535);
      else d32.push_back(c);
    }
  }
  std::vector<std::uint8_t> blob;
  appendArray(blob, runColumn);
  appendArray(blob, runZ0);
  appendArray(blob, runLength);
  if (encoding == "u16") appendArray(blob, d16);
  if (encoding == "u32") appendArray(blob, d32);
  if (encoding == "f32") appendArray(blob, df);
  appendArray(blob, floorBits);
  const std::string packed = deflated(blob);
  return {{"dims", {g.dims.x(), g.dims.y(), g.dims.z()}},
          {"origin", {g.origin.x(), g.origin.y(), g.origin.z()}},
          {"voxel", g.voxelSize},
          {"metric", distanceMetricName(n.metric)},
          {"snap_m", n.snap},
          {"exits", n.exits},
          {"exit_voxels", exitVoxels},
          {"moves", moves},
          {"runs", runColumn.size()},
          {"voxels", order.size()},
          {"distance_encoding", encoding},
          {"distance_unit_m", encoding == "f32" ? 1.0 : unit},
          {"bytes", blob.size()},
          {"space", base64(packed.data(), packed.size())}};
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
  n.index.reserve(field.space.voxelCount());
  for (int y = 0; y < g.dims.y(); ++y) {
    for (int x = 0; x < g.dims.x(); ++x) {
      for (std::uint32_t k = field.space.columnBegin(x, y); k < field.space.columnEnd(x, y); ++k) {
        const auto& run = field.space.runs()[k];
        for (int z = run.z0; z < run.z1; ++z) {
          const std::uint32_t i = run.first + static_cast<std::uint32_t>(z - run.z0);
          n.index.push_back(static_cast<std::uint32_t>(g.index(x, y, z)));
          n.distance.push_back(field.distance[i]);
          n.kind.push_back(field.kind[i]);
        }
      }
    }
  }
  return n;
}

std::string threeJsDirectory() {
  if (const char* dir = std::getenv("VOXNAV_THREE_DIR"); dir != nullptr && *dir != '\0') return dir;
  return "/usr/share/javascript/three";
}

namespace {
std::vector<std::pair<std::filesystem::path, std::string>> threeJsFiles() {
  const std::filesystem::path three = threeJsDirectory();
  return {{three / "build/three.min.js", "three.min.js"},
          {three / "examples/js/loaders/GLTFLoader.js", "GLTFLoader.js"},
          {three / "examples/js/controls/OrbitControls.js", "OrbitControls.js"}};
}
}  // namespace

bool threeJsInstalled() {
  for (const auto& [from, name] : threeJsFiles()) {
    if (!std::filesystem::is_regular_file(from)) return false;
  }
  return true;
}

std::vector<std::string> writeViewPage(const std::string& dir, const std::string& title, const Scene& scene,
                                       const ViewNavigation* nav) {
  namespace fs = std::filesystem;
  const std::vector<std::pair<fs::path, std::string>> libraries = threeJsFiles();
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
