#pragma once
/// \file gltf_check.h
/// \brief A reader and structural check of glTF 2.0 binaries (.glb) for tests, written from the
///        specification (sections 3.6 binary data, 3.7 geometry, 4.4 GLB), independent of
///        io/gltf.cpp: header and chunks, buffers, buffer views, accessors, min/max, indices.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace voxnav::test {

struct Glb {
  nlohmann::json json;
  std::vector<std::uint8_t> bin;
  std::vector<std::string> problems;  ///< empty when the file is well formed

  /// The floats of a float VEC3 accessor.
  [[nodiscard]] std::vector<float> floats(int accessor) const {
    const nlohmann::json& a = json["accessors"][accessor];
    const nlohmann::json& v = json["bufferViews"][a["bufferView"].get<int>()];
    const std::size_t n = a["count"].get<std::size_t>() * 3;
    std::vector<float> out(n);
    std::memcpy(out.data(), bin.data() + v.value("byteOffset", 0) + a.value("byteOffset", 0), n * sizeof(float));
    return out;
  }
  /// The values of an unsigned short or int SCALAR accessor.
  [[nodiscard]] std::vector<std::uint32_t> indices(int accessor) const {
    const nlohmann::json& a = json["accessors"][accessor];
    const nlohmann::json& v = json["bufferViews"][a["bufferView"].get<int>()];
    const std::uint8_t* p = bin.data() + v.value("byteOffset", 0) + a.value("byteOffset", 0);
    std::vector<std::uint32_t> out(a["count"].get<std::size_t>());
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (a["componentType"] == 5123) {
        std::uint16_t s;
        std::memcpy(&s, p + 2 * i, 2);
        out[i] = s;
      } else {
        std::memcpy(&out[i], p + 4 * i, 4);
      }
    }
    return out;
  }
};

inline std::uint32_t glbU32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | static_cast<std::uint32_t>(b[at + 1]) << 8 | static_cast<std::uint32_t>(b[at + 2]) << 16 |
         static_cast<std::uint32_t>(b[at + 3]) << 24;
}

/// Parses and checks a .glb; every violation found is listed in problems.
inline Glb checkGlb(const std::vector<std::uint8_t>& b) {
  Glb g;
  auto bad = [&](const std::string& s) { g.problems.push_back(s); };
  if (b.size() < 20) {
    bad("shorter than a header and a chunk");
    return g;
  }
  if (glbU32(b, 0) != 0x46546C67u) bad("magic is not glTF");
  if (glbU32(b, 4) != 2) bad("version is not 2");
  if (glbU32(b, 8) != b.size()) bad("header length " + std::to_string(glbU32(b, 8)) + " != file size " + std::to_string(b.size()));
  const std::uint32_t jsonLength = glbU32(b, 12);
  if (glbU32(b, 16) != 0x4E4F534Au) bad("first chunk is not JSON");
  if (jsonLength % 4 != 0) bad("JSON chunk not padded to 4 bytes");
  if (20 + static_cast<std::size_t>(jsonLength) > b.size()) {
    bad("JSON chunk runs past the file");
    return g;
  }
  try {
    g.json = nlohmann::json::parse(b.begin() + 20, b.begin() + 20 + jsonLength);
  } catch (const std::exception& e) {
    bad(std::string("JSON chunk does not parse: ") + e.what());
    return g;
  }
  std::size_t at = 20 + jsonLength;
  if (at < b.size()) {
    if (at + 8 > b.size()) {
      bad("truncated BIN chunk header");
      return g;
    }
    const std::uint32_t binLength = glbU32(b, at);
    if (glbU32(b, at + 4) != 0x004E4942u) bad("second chunk is not BIN");
    if (binLength % 4 != 0) bad("BIN chunk not padded to 4 bytes");
    if (at + 8 + binLength != b.size()) bad("BIN chunk length does not end the file");
    g.bin.assign(b.begin() + static_cast<std::ptrdiff_t>(at + 8), b.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(b.size(), at + 8 + binLength)));
  }
  const nlohmann::json& j = g.json;
  if (!j.contains("asset") || j["asset"].value("version", "") != "2.0") bad("asset.version is not 2.0");
  const std::size_t buffers = j.contains("buffers") ? j["buffers"].size() : 0;
  if (buffers > 1) bad("more than one buffer in a GLB");
  if (buffers == 1 && j["buffers"][0]["byteLength"].get<std::size_t>() > g.bin.size()) bad("buffer byteLength exceeds the BIN chunk");
  if (buffers == 1 && g.bin.size() - j["buffers"][0]["byteLength"].get<std::size_t>() > 3) bad("BIN chunk longer than its padding");
  for (const nlohmann::json& v : j.value("bufferViews", nlohmann::json::array())) {
    const std::size_t off = v.value("byteOffset", 0), len = v["byteLength"].get<std::size_t>();
    if (v["buffer"] != 0) bad("bufferView of a buffer other than 0");
    if (off + len > g.bin.size()) bad("bufferView past the buffer");
    if (off % 4 != 0) bad("bufferView not 4-aligned");
  }
  auto componentSize = [](int type) { return type == 5126 || type == 5125 ? 4 : type == 5123 || type == 5122 ? 2 : 1; };
  auto components = [](const std::string& t) { return t == "SCALAR" ? 1 : t == "VEC2" ? 2 : t == "VEC3" ? 3 : t == "VEC4" ? 4 : 0; };
  const nlohmann::json& views = j.value("bufferViews", nlohmann::json::array());
  for (const nlohmann::json& a : j.value("accessors", nlohmann::json::array())) {
    const int view = a["bufferView"].get<int>();
    if (view < 0 || static_cast<std::size_t>(view) >= views.size()) {
      bad("accessor of a missing bufferView");
      continue;
    }
    const int n = components(a["type"].get<std::string>());
    if (n == 0) bad("accessor type " + a["type"].get<std::string>());
    const std::size_t need = a.value("byteOffset", 0) + a["count"].get<std::size_t>() * static_cast<std::size_t>(n * componentSize(a["componentType"].get<int>()));
    if (need > views[view]["byteLength"].get<std::size_t>()) bad("accessor runs past its bufferView");
  }
  const std::size_t accessors = j.value("accessors", nlohmann::json::array()).size();
  for (const nlohmann::json& mesh : j.value("meshes", nlohmann::json::array())) {
    for (const nlohmann::json& p : mesh["primitives"]) {
      const int pos = p["attributes"].value("POSITION", -1);
      if (pos < 0 || static_cast<std::size_t>(pos) >= accessors) {
        bad("primitive without POSITION");
        continue;
      }
      const nlohmann::json& a = j["accessors"][pos];
      if (a["componentType"] != 5126 || a["type"] != "VEC3") bad("POSITION is not float VEC3");
      if (!a.contains("min") || !a.contains("max")) {
        bad("POSITION without min/max");
      } else {
        const std::vector<float> f = g.floats(pos);
        for (int c = 0; c < 3; ++c) {
          float lo = INFINITY, hi = -INFINITY;
          for (std::size_t i = c; i < f.size(); i += 3) lo = std::min(lo, f[i]), hi = std::max(hi, f[i]);
          if (lo != a["min"][c].get<float>() || hi != a["max"][c].get<float>()) bad("POSITION min/max do not bound the data");
        }
      }
      const std::size_t count = a["count"].get<std::size_t>();
      if (p["attributes"].contains("COLOR_0") && j["accessors"][p["attributes"]["COLOR_0"].get<int>()]["count"] != count) bad("COLOR_0 count");
      const int mode = p.value("mode", 4);
      if (p.contains("indices")) {
        const std::vector<std::uint32_t> idx = g.indices(p["indices"].get<int>());
        for (std::uint32_t i : idx) {
          if (i >= count) {
            bad("index past the vertices");
            break;
          }
        }
        if ((mode == 4 && idx.size() % 3 != 0) || (mode == 1 && idx.size() % 2 != 0)) bad("index count does not fit the mode");
      }
      if (p.contains("material") && p["material"].get<std::size_t>() >= j.value("materials", nlohmann::json::array()).size()) bad("missing material");
    }
  }
  for (const nlohmann::json& n : j.value("nodes", nlohmann::json::array())) {
    if (n.contains("mesh") && n["mesh"].get<std::size_t>() >= j["meshes"].size()) bad("node of a missing mesh");
  }
  for (const nlohmann::json& s : j.value("scenes", nlohmann::json::array())) {
    for (const nlohmann::json& n : s.value("nodes", nlohmann::json::array())) {
      if (n.get<std::size_t>() >= j.value("nodes", nlohmann::json::array()).size()) bad("scene of a missing node");
    }
  }
  return g;
}

}  // namespace voxnav::test
