// glTF 2.0 binary (.glb) from a Scene: the JSON by nlohmann, the binary chunk by hand.
//
// Layout (glTF 2.0 specification, sections 3.6 and 4.4): a 12-byte header (magic "glTF",
// version 2, total length), the JSON chunk padded with spaces and the BIN chunk padded with
// zeros, each to a multiple of 4 bytes. Every buffer view starts at a multiple of 4, so every
// accessor is aligned to its component size; vertex attributes have a 4-byte multiple element
// size (float VEC3: 12, unsigned byte VEC4: 4), so no byteStride is needed.

#include <voxnav/io/gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <voxnav/io/atomic_file.h>

namespace voxnav::io {

namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67u;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534Au;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942u;   // "BIN\0"
constexpr int kFloat = 5126, kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// sRGB byte -> linear byte (IEC 61966-2-1), as glTF's COLOR_0 and baseColorFactor are linear.
double srgbToLinear(std::uint8_t c) {
  const double s = c / 255.0;
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

// srgbToLinear of every byte, as bytes (COLOR_0 is normalized unsigned bytes).
std::array<std::uint8_t, 256> linearBytes() {
  std::array<std::uint8_t, 256> lin{};
  for (int c = 0; c < 256; ++c) {
    lin[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(255.0 * srgbToLinear(static_cast<std::uint8_t>(c))));
  }
  return lin;
}

nlohmann::json toJson(const SceneValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  if (const auto* d = std::get_if<double>(&v)) return std::isfinite(*d) ? nlohmann::json(*d) : nlohmann::json(nullptr);
  nlohmann::json a = nlohmann::json::array();
  for (double d : std::get<std::vector<double>>(v)) a.push_back(std::isfinite(d) ? nlohmann::json(d) : nlohmann::json(nullptr));
  return a;
}

nlohmann::json toJson(const SceneExtras& extras) {
  nlohmann::json o = nlohmann::json::object();
  for (const auto& [key, value] : extras) o[key] = toJson(value);
  return o;
}

class GlbBuilder {
 public:
  // Appends `bytes` as a buffer view (4-aligned) and returns its index.
  int view(const void* data, std::size_t bytes, int target) {
    while (bin_.size() % 4 != 0) bin_.push_back(0);
    const std::size_t offset = bin_.size();
    bin_.resize(offset + bytes);
    if (bytes > 0) std::memcpy(bin_.data() + offset, data, bytes);
    views_.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}, {"target", target}});
    return static_cast<int>(views_.size()) - 1;
  }
  int accessor(nlohmann::json a) {
    accessors_.push_back(std::move(a));
    return static_cast<int>(accessors_.size()) - 1;
  }
  std::vector<std::uint8_t>& bin() { return bin_; }
  nlohmann::json& views() { return views_; }
  nlohmann::json& accessors() { return accessors_; }

 private:
  std::vector<std::uint8_t> bin_;
  nlohmann::json views_ = nlohmann::json::array();
  nlohmann::json accessors_ = nlohmann::json::array();
};

int modeOf(SceneMode m) {
  switch (m) {
    case SceneMode::Points: return 0;
    case SceneMode::Lines: return 1;
    case SceneMode::Triangles: break;
  }
  return 4;
}

void checkNode(const SceneNode& n) {
  const std::size_t count = n.positions.size();
  if (!n.colours.empty() && n.colours.size() != count) {
    throw std::invalid_argument("encodeGlb: node '" + n.name + "' has " + std::to_string(n.colours.size()) + " colours for " +
                                std::to_string(count) + " positions");
  }
  const std::size_t per = n.mode == SceneMode::Triangles ? 3 : n.mode == SceneMode::Lines ? 2 : 1;
  if (n.indices.size() % per != 0) throw std::invalid_argument("encodeGlb: node '" + n.name + "': the index count is not a multiple of " + std::to_string(per));
  for (std::uint32_t i : n.indices) {
    if (i >= count) throw std::invalid_argument("encodeGlb: node '" + n.name + "' has an index past its positions");
  }
  if (count > std::numeric_limits<std::uint32_t>::max()) throw std::invalid_argument("encodeGlb: node '" + n.name + "' has too many positions");
}

}  // namespace

std::vector<std::uint8_t> encodeGlb(const Scene& scene) {
  GlbBuilder b;
  nlohmann::json nodes = nlohmann::json::array(), meshes = nlohmann::json::array(), materials = nlohmann::json::array();
  bool anyUnlit = false;
  std::vector<int> roots;
  for (const SceneNode& n : scene.nodes) {
    checkNode(n);
    if (n.positions.empty()) continue;
    // POSITION, in glTF's frame, with the min/max the specification requires.
    std::vector<float> pos;
    pos.reserve(n.positions.size() * 3);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()), hi = -lo;
    for (const Eigen::Vector3f& p : n.positions) {
      if (!p.allFinite()) throw std::invalid_argument("encodeGlb: node '" + n.name + "' has a non-finite position");
      const Eigen::Vector3f q = toGltfFrame(p);
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
      pos.insert(pos.end(), {q.x(), q.y(), q.z()});
    }
    nlohmann::json attributes;
    attributes["POSITION"] = b.accessor({{"bufferView", b.view(pos.data(), pos.size() * sizeof(float), kArrayBuffer)},
                                         {"componentType", kFloat},
                                         {"count", n.positions.size()},
                                         {"type", "VEC3"},
                                         {"min", {lo.x(), lo.y(), lo.z()}},
                                         {"max", {hi.x(), hi.y(), hi.z()}}});
    if (!n.colours.empty()) {
      std::vector<std::uint8_t> rgba;
      rgba.reserve(n.colours.size() * 4);
      static const std::array<std::uint8_t, 256> lin = linearBytes();
      for (const Rgb& c : n.colours) rgba.insert(rgba.end(), {lin[c.r], lin[c.g], lin[c.b], 255});
      attributes["COLOR_0"] = b.accessor({{"bufferView", b.view(rgba.data(), rgba.size(), kArrayBuffer)},
                                          {"componentType", kUnsignedByte},
                                          {"normalized", true},
                                          {"count", n.colours.size()},
                                          {"type", "VEC4"}});
    }
    nlohmann::json primitive = {{"attributes", attributes}, {"mode", modeOf(n.mode)}, {"material", materials.size()}};
    if (!n.indices.empty()) {
      int view = 0, type = kUnsignedInt;
      if (n.positions.size() <= 65535) {
        std::vector<std::uint16_t> idx(n.indices.begin(), n.indices.end());
        view = b.view(idx.data(), idx.size() * sizeof(std::uint16_t), kElementArrayBuffer);
        type = kUnsignedShort;
      } else {
        view = b.view(n.indices.data(), n.indices.size() * sizeof(std::uint32_t), kElementArrayBuffer);
      }
      primitive["indices"] = b.accessor({{"bufferView", view}, {"componentType", type}, {"count", n.indices.size()}, {"type", "SCALAR"}});
    }
    // The material: linear base colour, dielectric and rough (voxels have no sheen).
    const SceneMaterial& m = n.material;
    nlohmann::json mat = {{"name", n.name},
                          {"pbrMetallicRoughness",
                           {{"baseColorFactor", {srgbToLinear(m.colour.r), srgbToLinear(m.colour.g), srgbToLinear(m.colour.b), m.opacity}},
                            {"metallicFactor", 0.0},
                            {"roughnessFactor", 1.0}}}};
    if (m.opacity < 1.0f) mat["alphaMode"] = "BLEND";
    if (m.doubleSided) mat["doubleSided"] = true;
    if (m.unlit) {
      mat["extensions"] = {{"KHR_materials_unlit", nlohmann::json::object()}};
      anyUnlit = true;
    }
    materials.push_back(mat);
    meshes.push_back({{"name", n.name}, {"primitives", {primitive}}});
    nlohmann::json extras = toJson(n.extras);
    extras["layer"] = n.layer;
    roots.push_back(static_cast<int>(nodes.size()));
    nodes.push_back({{"name", n.name}, {"mesh", meshes.size() - 1}, {"extras", extras}});
  }

  nlohmann::json legends = nlohmann::json::array();
  for (const SceneLegend& l : scene.legends) {
    nlohmann::json bands = nlohmann::json::array();
    for (const SceneLegend::Band& band : l.bands) {
      nlohmann::json j = {{"from", band.from}, {"to", band.to}, {"rgb", {band.colour.r, band.colour.g, band.colour.b}}};
      if (!band.label.empty()) j["label"] = band.label;
      bands.push_back(j);
    }
    legends.push_back({{"layer", l.layer}, {"quantity", l.quantity}, {"unit", l.unit}, {"bands", bands}});
  }
  nlohmann::json sceneExtras = toJson(scene.extras);
  sceneExtras["legends"] = legends;
  sceneExtras["frame"] = "glTF y-up metres; voxnav world (x, y, z) is glTF (x, z, -y)";

  nlohmann::json doc = {{"asset", {{"version", "2.0"}, {"generator", "voxnav"}}},
                        {"scene", 0},
                        {"scenes", {{{"name", "voxnav"}, {"nodes", roots}, {"extras", sceneExtras}}}}};
  if (!nodes.empty()) {
    doc["nodes"] = nodes;
    doc["meshes"] = meshes;
    doc["materials"] = materials;
    doc["accessors"] = b.accessors();
    doc["bufferViews"] = b.views();
  }
  while (b.bin().size() % 4 != 0) b.bin().push_back(0);
  if (!b.bin().empty()) doc["buffers"] = {{{"byteLength", b.bin().size()}}};
  if (anyUnlit) doc["extensionsUsed"] = {"KHR_materials_unlit"};

  std::string json = doc.dump();
  while (json.size() % 4 != 0) json.push_back(' ');
  const std::size_t total = 12 + 8 + json.size() + (b.bin().empty() ? 0 : 8 + b.bin().size());
  if (total > std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("encodeGlb: the scene needs " + std::to_string(total) + " bytes, more than a .glb holds (4 GiB)");
  }
  std::vector<std::uint8_t> out;
  out.reserve(total);
  auto u32 = [&](std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
  };
  u32(kGlbMagic);
  u32(2);
  u32(static_cast<std::uint32_t>(total));
  u32(static_cast<std::uint32_t>(json.size()));
  u32(kChunkJson);
  out.insert(out.end(), json.begin(), json.end());
  if (!b.bin().empty()) {
    u32(static_cast<std::uint32_t>(b.bin().size()));
    u32(kChunkBin);
    out.insert(out.end(), b.bin().begin(), b.bin().end());
  }
  return out;
}

void writeGlb(const std::string& path, const Scene& scene) {
  const std::vector<std::uint8_t> bytes = encodeGlb(scene);
  writeAtomically(path, [&](const std::string& temp) {
    std::FILE* f = std::fopen(temp.c_str(), "wb");
    if (f == nullptr) throw std::runtime_error("cannot write " + path);
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    if (std::fclose(f) != 0 || !ok) throw std::runtime_error("cannot write " + path + " (disk full?)");
  });
}

}  // namespace voxnav::io
