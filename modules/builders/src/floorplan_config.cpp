/// \file floorplan_config.cpp
/// \brief The floor plan config: JSON (comments allowed) -> FloorplanConfig, every value checked.
///
/// Every error names the file and the JSON key path of the offending value ("slabs[2].thickness:
/// expected a positive number"), so a plan author can find it without reading the parser. Unknown
/// keys are refused (a misspelt "thicknes" would otherwise silently become the default), except
/// keys beginning with "_" or "comment", which are free for notes. Relative image paths are resolved
/// against the config's directory. Cost: linear in the text.

#include <voxnav/builders/floorplan.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include <voxnav/core/errors.h>

namespace voxnav {
namespace {

using nlohmann::json;
constexpr double kMetresPerFoot = 0.3048;

/// Reads typed values out of one JSON object, naming `path.key` in every error.
class Reader {
 public:
  Reader(const std::string& file, const std::string& baseDir) : file_(file), baseDir_(baseDir) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw InputError(file_, (path.empty() ? std::string() : path + ": ") + message);
  }

  static std::string key(const std::string& path, const std::string& k) { return path.empty() ? k : path + "." + k; }
  static std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

  const json& object(const json& v, const std::string& path) const {
    if (!v.is_object()) fail(path, "expected an object");
    return v;
  }
  /// Refuses keys not in `allowed` (and not notes).
  void onlyKeys(const json& obj, const std::string& path, const std::set<std::string>& allowed) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      const std::string& k = it.key();
      if (allowed.count(k) || k.rfind('_', 0) == 0 || k.rfind("comment", 0) == 0) continue;
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(key(path, k), "unknown key (expected one of: " + list + ")");
    }
  }
  const json* find(const json& obj, const std::string& k) const {
    const auto it = obj.find(k);
    return it == obj.end() ? nullptr : &*it;
  }
  const json& require(const json& obj, const std::string& path, const std::string& k) const {
    const json* v = find(obj, k);
    if (!v) fail(key(path, k), "missing (required)");
    return *v;
  }
  double number(const json& v, const std::string& path) const {
    if (!v.is_number()) fail(path, "expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, "expected a finite number");
    return d;
  }
  double positive(const json& v, const std::string& path) const {
    if (!v.is_number() || !(v.get<double>() > 0.0) || !std::isfinite(v.get<double>())) {
      fail(path, "expected a positive number");
    }
    return v.get<double>();
  }
  int integer(const json& v, const std::string& path, int minimum, const std::string& what) const {
    if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>())) {
      fail(path, "expected " + what);
    }
    const double d = v.get<double>();
    if (d < minimum || d > 1e9) fail(path, "expected " + what);
    return static_cast<int>(d);
  }
  std::string string(const json& v, const std::string& path) const {
    if (!v.is_string()) fail(path, "expected a string");
    return v.get<std::string>();
  }
  /// An image path: non-empty, resolved against the config's directory.
  std::string imagePath(const json& v, const std::string& path) const {
    const std::string s = string(v, path);
    if (s.empty()) fail(path, "expected a file name");
    const std::filesystem::path p(s);
    return p.is_absolute() || baseDir_.empty() ? s : (std::filesystem::path(baseDir_) / p).string();
  }

  FloorplanSlab slab(const json& v, const std::string& path, bool allowSteps) const {
    object(v, path);
    onlyKeys(v, path, allowSteps ? std::set<std::string>{"image", "elevation", "thickness", "steps"}
                                 : std::set<std::string>{"image", "elevation", "thickness"});
    FloorplanSlab s;
    s.image = imagePath(require(v, path, "image"), key(path, "image"));
    s.elevation = number(require(v, path, "elevation"), key(path, "elevation"));
    s.thickness = positive(require(v, path, "thickness"), key(path, "thickness"));
    if (const json* steps = allowSteps ? find(v, "steps") : nullptr) {
      const std::string sp = key(path, "steps");
      object(*steps, sp);
      for (auto it = steps->begin(); it != steps->end(); ++it) {
        const std::string kp = sp + ".\"" + it.key() + "\"";
        int level = -1;
        std::size_t used = 0;
        try {
          level = std::stoi(it.key(), &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != it.key().size() || level < 1 || level > 254) {
          fail(kp, "expected a grey level 1..254 as the key (0 is the slab, 255 is nothing)");
        }
        s.steps[level] = positive(it.value(), kp);
      }
    }
    return s;
  }

 private:
  std::string file_;
  std::string baseDir_;
};

}  // namespace

std::vector<std::string> FloorplanConfig::imageFiles() const {
  std::vector<std::string> out;
  for (const auto& s : slabs) out.push_back(s.image);
  for (const auto& s : storeys) out.push_back(s.walls);
  return out;
}

void FloorplanConfig::validate() const {
  const std::string f = file.empty() ? std::string("<config>") : file;
  auto fail = [&](const std::string& path, const std::string& message) { throw InputError(f, path + ": " + message); };
  if (!(pixelsPerMetre > 0.0) || !std::isfinite(pixelsPerMetre)) fail("scale", "missing or not a positive number");
  if (downscale < 1) fail("downscale", "expected an integer >= 1");
  if (!origin.allFinite()) fail("origin", "expected two finite numbers");
  if (slabs.empty()) fail("slabs", "expected at least one slab");
  for (std::size_t i = 0; i < slabs.size(); ++i) {
    const std::string p = "slabs[" + std::to_string(i) + "]";
    const FloorplanSlab& s = slabs[i];
    if (s.image.empty()) fail(p + ".image", "expected a file name");
    if (!std::isfinite(s.elevation)) fail(p + ".elevation", "expected a finite number");
    if (!(s.thickness > 0.0) || !std::isfinite(s.thickness)) fail(p + ".thickness", "expected a positive number");
    for (const auto& [level, h] : s.steps) {
      if (level < 1 || level > 254) fail(p + ".steps", "grey level " + std::to_string(level) + " is not in 1..254");
      if (!(h > 0.0) || !std::isfinite(h)) fail(p + ".steps.\"" + std::to_string(level) + "\"", "expected a positive number");
    }
  }
  for (std::size_t i = 0; i < storeys.size(); ++i) {
    const std::string p = "storeys[" + std::to_string(i) + "]";
    const FloorplanStorey& s = storeys[i];
    if (s.walls.empty()) fail(p + ".walls", "expected a file name");
    if (s.slab < 0 || s.slab >= static_cast<int>(slabs.size())) {
      fail(p + ".slab", "slab " + std::to_string(s.slab) + " does not exist (the config has " +
                            std::to_string(slabs.size()) + " slab" + (slabs.size() == 1 ? "" : "s") + ", 0.." +
                            std::to_string(slabs.size() - 1) + ")");
    }
    if (!(s.height > 0.0) || !std::isfinite(s.height)) fail(p + ".height", "expected a positive number");
  }
  if (roofSlab && (*roofSlab < 0 || *roofSlab >= static_cast<int>(slabs.size()))) {
    fail("roof.slab", "slab " + std::to_string(*roofSlab) + " does not exist");
  }
}

FloorplanConfig parseFloorplanConfig(const std::string& text, const std::string& file) {
  json root;
  try {
    root = json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {
    // e.what() reads "[json.exception.parse_error.101] parse error at line 3, column 5: ..." or,
    // for a number beyond a double (1e400, found by fuzz_floorplan_config), "[json.exception.
    // out_of_range.406] number overflow parsing '1e400'".
    std::string m = e.what();
    const std::size_t at = m.find("] ");
    throw InputError(file, "invalid JSON: " + (at == std::string::npos ? m : m.substr(at + 2)));
  }
  const std::string baseDir = std::filesystem::path(file).parent_path().string();
  const Reader r(file, baseDir);
  r.object(root, "");
  if (!root.is_object()) r.fail("", "expected a JSON object at the top level");
  r.onlyKeys(root, "", {"name", "scale", "downscale", "origin", "slabs", "storeys", "roof"});

  FloorplanConfig c;
  c.file = file;
  if (const json* n = r.find(root, "name")) c.name = r.string(*n, "name");

  const json* scale = r.find(root, "scale");
  if (!scale) r.fail("scale", "missing (required): give {\"pixels_per_metre\": S} or {\"pixels_per_foot\": S}");
  r.object(*scale, "scale");
  r.onlyKeys(*scale, "scale", {"pixels_per_metre", "pixels_per_foot"});
  const json* ppm = r.find(*scale, "pixels_per_metre");
  const json* ppf = r.find(*scale, "pixels_per_foot");
  if (ppm && ppf) r.fail("scale", "give exactly one of pixels_per_metre and pixels_per_foot, not both");
  if (!ppm && !ppf) r.fail("scale", "missing: give pixels_per_metre or pixels_per_foot");
  c.pixelsPerMetre = ppm ? r.positive(*ppm, "scale.pixels_per_metre")
                         : r.positive(*ppf, "scale.pixels_per_foot") / kMetresPerFoot;

  if (const json* d = r.find(root, "downscale")) c.downscale = r.integer(*d, "downscale", 1, "an integer >= 1");

  if (const json* o = r.find(root, "origin")) {
    if (!o->is_array() || o->size() != 2) r.fail("origin", "expected [x, y] in metres");
    c.origin = {r.number((*o)[0], "origin[0]"), r.number((*o)[1], "origin[1]")};
  }

  const json& slabs = r.require(root, "", "slabs");
  if (!slabs.is_array() || slabs.empty()) r.fail("slabs", "expected a non-empty array of slabs");
  for (std::size_t i = 0; i < slabs.size(); ++i) c.slabs.push_back(r.slab(slabs[i], Reader::index("slabs", i), true));

  if (const json* storeys = r.find(root, "storeys")) {
    if (!storeys->is_array()) r.fail("storeys", "expected an array of storeys");
    for (std::size_t i = 0; i < storeys->size(); ++i) {
      const std::string p = Reader::index("storeys", i);
      const json& s = r.object((*storeys)[i], p);
      r.onlyKeys(s, p, {"walls", "slab", "height"});
      FloorplanStorey st;
      st.walls = r.imagePath(r.require(s, p, "walls"), p + ".walls");
      st.slab = r.integer(r.require(s, p, "slab"), p + ".slab", 0, "a slab index (an integer >= 0)");
      st.height = r.positive(r.require(s, p, "height"), p + ".height");
      c.storeys.push_back(st);
    }
  }

  if (const json* roof = r.find(root, "roof")) {
    r.object(*roof, "roof");
    if (roof->contains("slab")) {
      r.onlyKeys(*roof, "roof", {"slab"});
      c.roofSlab = r.integer((*roof)["slab"], "roof.slab", 0, "a slab index (an integer >= 0)");
    } else {
      c.slabs.push_back(r.slab(*roof, "roof", false));
      c.roofSlab = static_cast<int>(c.slabs.size()) - 1;
    }
  }
  c.validate();
  return c;
}

FloorplanConfig readFloorplanConfig(const std::string& path, const TextReader& reader) {
  if (!reader) throw std::invalid_argument("readFloorplanConfig: no reader for " + path + " (io::tryReadTextFile reads files)");
  const std::optional<std::string> text = reader(path);
  if (!text) throw InputError(path, "cannot open the floor plan config");
  return parseFloorplanConfig(*text, path);
}

}  // namespace voxnav
