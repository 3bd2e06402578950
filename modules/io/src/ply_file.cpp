// PLY files (Stanford polygon format) as point clouds, read and written by our own code.
//
// Reading maps the file (file_bytes.h) and parses the header: the format (ascii,
// binary_little_endian, binary_big_endian), the elements in order with their counts and
// properties (scalars of the eight PLY types under their old and new names, and lists). The
// elements are then walked in file order until the vertices and, when declared, PCL's `camera`
// element have been read; everything after (faces, range grids) is ignored, and other elements
// before them are skipped: an element of scalars only in one jump (count x record size, checked
// against the file's size), one with lists record by record. The vertices' x y z (float or
// double) come out in one memcpy when they are the whole little-endian record as floats, else by
// a strided copy (bytes swapped for big-endian) or, in ascii, std::from_chars per value. The
// size the header declares (count x the smallest record) is checked against the bytes left
// before the points are allocated. PCL's camera element gives the pose: view_px/py/pz the
// position, x_axis/y_axis/z_axis the rows of the rotation (PCL's PLYWriter; its own reader drops
// them, docs/scans.md).
//
// Writing: the header (x y z as float; the camera element when asked), then the vertices:
// little-endian points without skipping go to the file straight from the PointSet; otherwise in
// 4 MB chunks (finite points only for scans; 32-bit words swapped for big-endian; shortest exact
// numbers for ascii). Cost: O(file size) to read, O(points) to write.

#include "cloud_codec.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>
#include <voxnav/io/atomic_file.h>

#include "file_bytes.h"

namespace voxnav::io {

const char* plyEncodingName(PlyEncoding encoding) {
  switch (encoding) {
    case PlyEncoding::Ascii: return "ascii";
    case PlyEncoding::BinaryLittleEndian: return "binary_little_endian";
    case PlyEncoding::BinaryBigEndian: return "binary_big_endian";
  }
  return "?";
}

namespace detail {
namespace {

enum class PlyType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool plyTypeOf(std::string_view s, PlyType& t) {
  static const std::pair<const char*, PlyType> kNames[] = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},   {"uint8", PlyType::UInt8},
      {"short", PlyType::Int16},   {"int16", PlyType::Int16},     {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},
      {"int", PlyType::Int32},     {"int32", PlyType::Int32},     {"uint", PlyType::UInt32},   {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64}, {"float64", PlyType::Float64}};
  for (const auto& [name, type] : kNames) {
    if (s == name) return t = type, true;
  }
  return false;
}

std::size_t plySize(PlyType t) {
  switch (t) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

template <typename T>
T loadSwapped(const char* p, bool swap) {
  char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

double plyValue(const char* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::Int8: return static_cast<std::int8_t>(*p);
    case PlyType::UInt8: return static_cast<std::uint8_t>(*p);
    case PlyType::Int16: return loadSwapped<std::int16_t>(p, swap);
    case PlyType::UInt16: return loadSwapped<std::uint16_t>(p, swap);
    case PlyType::Int32: return loadSwapped<std::int32_t>(p, swap);
    case PlyType::UInt32: return loadSwapped<std::uint32_t>(p, swap);
    case PlyType::Float32: return loadSwapped<float>(p, swap);
    case PlyType::Float64: return loadSwapped<double>(p, swap);
  }
  return 0.0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;
  bool list = false;
  PlyType countType = PlyType::UInt8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  [[nodiscard]] bool hasLists() const {
    return std::any_of(properties.begin(), properties.end(), [](const PlyProperty& p) { return p.list; });
  }
  /// Bytes of a binary record without lists; with lists, its smallest size (empty lists).
  [[nodiscard]] std::size_t minRecordBytes() const {
    std::size_t s = 0;
    for (const auto& p : properties) s += plySize(p.list ? p.countType : p.type);
    return s;
  }
  [[nodiscard]] int find(const char* n) const {
    for (std::size_t i = 0; i < properties.size(); ++i) {
      if (properties[i].name == n && !properties[i].list) return static_cast<int>(i);
    }
    return -1;
  }
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::BinaryLittleEndian;
  std::vector<PlyElement> elements;
  std::size_t dataOffset = 0;
  int dataLine = 0;  ///< the end_header line
};

PlyHeader parsePlyHeader(const std::string& path, const char* data, std::size_t size) {
  PlyHeader h;
  LineCursor cur{data, data + size};
  std::vector<std::string_view> w;
  const char* b;
  const char* e;
  if (!cur.next(b, e) || std::string_view(b, static_cast<std::size_t>(e - b)) != "ply") {
    throw InputError(path, "not a PLY file (no 'ply' magic line)", 1);
  }
  bool haveFormat = false;
  for (;;) {
    if (!cur.next(b, e)) throw InputError(path, "the PLY header has no end_header line (truncated?)");
    splitWords(b, e, w);
    auto bad = [&](const std::string& why) { throw InputError(path, why, cur.line); };
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") bad("expected 'format <encoding> 1.0'");
      if (w[1] == "ascii") h.encoding = PlyEncoding::Ascii;
      else if (w[1] == "binary_little_endian") h.encoding = PlyEncoding::BinaryLittleEndian;
      else if (w[1] == "binary_big_endian") h.encoding = PlyEncoding::BinaryBigEndian;
      else bad("unknown PLY format '" + std::string(w[1].substr(0, 40)) + "'");
      haveFormat = true;
    } else if (w[0] == "element") {
      PlyElement el;
      if (w.size() != 3 || !parseWord(w[2], el.count)) bad("expected 'element <name> <count>'");
      el.name = std::string(w[1]);
      h.elements.push_back(std::move(el));
    } else if (w[0] == "property") {
      if (h.elements.empty()) bad("a property before any element");
      PlyProperty p;
      const bool ok = w.size() == 3   ? plyTypeOf(w[1], p.type)
                      : w.size() == 5 ? (w[1] == "list" && plyTypeOf(w[2], p.countType) && plyTypeOf(w[3], p.type))
                                      : false;
      if (!ok) bad("expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
      p.list = w.size() == 5;
      if (p.list && (p.countType == PlyType::Float32 || p.countType == PlyType::Float64)) bad("a list count must be an integer type");
      p.name = std::string(w.back());
      h.elements.back().properties.push_back(std::move(p));
    } else if (w[0] == "end_header") {
      if (!haveFormat) bad("the PLY header has no format line");
      h.dataOffset = static_cast<std::size_t>(cur.pos - data);
      h.dataLine = cur.line;
      return h;
    } else {
      bad("unexpected PLY header line '" + std::string(b, static_cast<std::size_t>(std::min<std::ptrdiff_t>(e - b, 40))) + "'");
    }
  }
}

/// Refuses an element whose records (at least `minBytes` each) cannot fit the `left` bytes.
void checkRecordsFit(const std::string& path, const PlyElement& el, std::size_t minBytes, std::size_t left) {
  if (minBytes > 0 && el.count > left / minBytes) {
    throw InputError(path, "element '" + el.name + "' declares " + std::to_string(el.count) + " records of at least " +
                               std::to_string(minBytes) + " bytes, the file holds " + std::to_string(left) + " more (truncated?)");
  }
}

/// Walks the binary records of an element; calls `record(begin)` for each. Checks every read.
template <typename F>
const char* walkBinary(const std::string& path, const PlyElement& el, const char* p, const char* end, bool swap, F&& record) {
  const std::size_t fixed = el.minRecordBytes();
  checkRecordsFit(path, el, fixed, static_cast<std::size_t>(end - p));
  const bool lists = el.hasLists();
  // Records of no properties take no bytes and hold nothing: a count of 10^18 of them (found by
  // fuzzing) must not cost 10^18 iterations.
  if (!lists && fixed == 0) return p;
  for (std::uint64_t i = 0; i < el.count; ++i) {
    const char* r = p;
    if (!lists) {
      p += fixed;
    } else {
      for (const auto& prop : el.properties) {
        const std::size_t cs = plySize(prop.list ? prop.countType : prop.type);
        if (static_cast<std::size_t>(end - p) < cs) throw InputError(path, "the data ends inside element '" + el.name + "' (truncated?)");
        if (!prop.list) {
          p += cs;
          continue;
        }
        const double n = plyValue(p, prop.countType, swap);
        p += cs;
        if (n < 0 || n * static_cast<double>(plySize(prop.type)) > static_cast<double>(end - p)) {
          throw InputError(path, "a list of element '" + el.name + "' runs past the end of the file (truncated or corrupt)");
        }
        p += static_cast<std::size_t>(n) * plySize(prop.type);
      }
    }
    record(r);
  }
  return p;
}

/// PCL's camera element: view_px/py/pz, then the rows of the rotation (x_axis, y_axis, z_axis).
Pose poseFromCamera(const std::string& path, const Eigen::Matrix<double, 12, 1>& cam) {
  Eigen::Matrix3d r;
  r << cam[3], cam[4], cam[5], cam[6], cam[7], cam[8], cam[9], cam[10], cam[11];
  if (!cam.allFinite() || !(r * r.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-4) || r.determinant() < 0) {
    throw InputError(path, "the camera element's x_axis, y_axis, z_axis are not the rows of a rotation");
  }
  Pose pose;
  pose.position = cam.head<3>();
  pose.orientation = Eigen::Quaterniond(r).normalized();
  return pose;
}

constexpr const char* kCameraNames[12] = {"view_px", "view_py", "view_pz", "x_axisx", "x_axisy", "x_axisz",
                                          "y_axisx", "y_axisy", "y_axisz", "z_axisx", "z_axisy", "z_axisz"};

/// The coordinates' property indices of a vertex element (checked: float or double, no list before them).
void findCoordinates(const std::string& path, const PlyElement& el, int ix[3]) {
  for (int a = 0; a < 3; ++a) {
    const std::string name(1, static_cast<char>('x' + a));
    ix[a] = el.find(name.c_str());
    if (ix[a] < 0) throw InputError(path, "the point cloud has no '" + name + "' field");
    const PlyType t = el.properties[ix[a]].type;
    if (t != PlyType::Float32 && t != PlyType::Float64) throw InputError(path, "the '" + name + "' field is not float or double");
    for (int k = 0; k < ix[a]; ++k) {
      if (el.properties[k].list) throw InputError(path, "vertex lists before the coordinates are not supported");
    }
  }
}

void allocateVertices(const std::string& path, std::uint64_t count, OrganisedCloud& out) {
  if (count > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) throw InputError(path, "too many vertices");
  requireMemory(checkedBytes(count, sizeof(Eigen::Vector3f), "vertices"), "the vertices of " + path);
  resizeOnHugePages(out.points, count);
  out.width = static_cast<int>(count);
  out.height = 1;
}

OrganisedCloud readPlyBinary(const std::string& path, const PlyHeader& h, const char* p, const char* end) {
  const bool swap = h.encoding == PlyEncoding::BinaryBigEndian;
  OrganisedCloud out;
  bool haveVertices = false;
  const bool wantCamera = std::any_of(h.elements.begin(), h.elements.end(), [](const PlyElement& e) { return e.name == "camera"; });
  bool haveCamera = false;
  for (const PlyElement& el : h.elements) {
    if (haveVertices && (haveCamera || !wantCamera)) break;
    std::vector<std::size_t> offsets(el.properties.size());
    for (std::size_t i = 0, o = 0; i < el.properties.size(); ++i) {
      offsets[i] = o;
      o += plySize(el.properties[i].type);
    }
    if (el.name == "vertex" && !haveVertices) {
      int ix[3];
      findCoordinates(path, el, ix);
      const std::size_t fixed = el.minRecordBytes();
      checkRecordsFit(path, el, fixed, static_cast<std::size_t>(end - p));
      allocateVertices(path, el.count, out);
      const bool direct = !swap && !el.hasLists() && fixed == sizeof(Eigen::Vector3f) && ix[0] == 0 && ix[1] == 1 && ix[2] == 2 &&
                          el.properties[0].type == PlyType::Float32 && el.properties[1].type == PlyType::Float32 &&
                          el.properties[2].type == PlyType::Float32;
      if (direct) {
        if (el.count > 0) std::memcpy(static_cast<void*>(out.points.data()), p, el.count * fixed);
        p += el.count * fixed;
      } else {
        std::size_t i = 0;
        p = walkBinary(path, el, p, end, swap, [&](const char* r) {
          Eigen::Vector3f& q = out.points[i++];
          for (int a = 0; a < 3; ++a) q[a] = static_cast<float>(plyValue(r + offsets[ix[a]], el.properties[ix[a]].type, swap));
        });
      }
      haveVertices = true;
    } else if (el.name == "camera" && !haveCamera) {
      Eigen::Matrix<double, 12, 1> cam = Eigen::Matrix<double, 12, 1>::Zero();
      bool first = true;
      p = walkBinary(path, el, p, end, swap, [&](const char* r) {
        if (!first || el.hasLists()) return;
        first = false;
        for (int k = 0; k < 12; ++k) {
          const int i = el.find(kCameraNames[k]);
          if (i >= 0) cam[k] = plyValue(r + offsets[i], el.properties[i].type, swap);
        }
      });
      if (el.count > 0) out.viewpoint = poseFromCamera(path, cam);
      haveCamera = true;
    } else {
      p = walkBinary(path, el, p, end, swap, [](const char*) {});
    }
  }
  if (!haveVertices) throw InputError(path, "the PLY file has no vertex element");
  return out;
}

/// The ascii records of an element, one a line: calls `record(begin, end)` with each line.
template <typename F>
void walkAscii(const std::string& path, const PlyElement& el, LineCursor& cur, F&& record) {
  const char* b;
  const char* e;
  for (std::uint64_t i = 0; i < el.count; ++i) {
    if (!cur.next(b, e)) {
      throw InputError(path, "the file ends after " + std::to_string(i) + " of " + std::to_string(el.count) + " '" + el.name +
                                 "' records (truncated?)", cur.line);
    }
    record(b, e);
  }
}

float asciiCoordinate(const std::string& path, const char* t, const char* p, bool isDouble, int line) {
  if (*t == '+') ++t;
  std::from_chars_result r;
  float v = 0.0f;
  if (isDouble) {
    double d = 0.0;
    r = std::from_chars(t, p, d);
    v = static_cast<float>(d);
  } else {
    r = std::from_chars(t, p, v);
  }
  if (r.ec != std::errc() || r.ptr != p || t == p) {
    throw InputError(path, "not a number: '" + std::string(t, static_cast<std::size_t>(std::min<std::ptrdiff_t>(p - t, 40))) + "'", line);
  }
  return v;
}

OrganisedCloud readPlyAscii(const std::string& path, const PlyHeader& h, const char* p, const char* end) {
  OrganisedCloud out;
  LineCursor cur{p, end, h.dataLine};
  std::vector<std::string_view> words;
  bool haveVertices = false, haveCamera = false;
  const bool wantCamera = std::any_of(h.elements.begin(), h.elements.end(), [](const PlyElement& e) { return e.name == "camera"; });
  for (const PlyElement& el : h.elements) {
    if (haveVertices && (haveCamera || !wantCamera)) break;
    if (el.name == "vertex" && !haveVertices) {
      int ix[3];
      findCoordinates(path, el, ix);
      const int last = *std::max_element(ix, ix + 3);
      checkRecordsFit(path, el, 2 * static_cast<std::size_t>(last + 1), static_cast<std::size_t>(end - cur.pos) + 1);
      allocateVertices(path, el.count, out);
      signed char axis[3 * 1024];
      if (last >= 3 * 1024) throw InputError(path, "the coordinates come after more than 3072 vertex properties");
      std::fill(axis, axis + last + 1, static_cast<signed char>(-1));
      for (int a = 0; a < 3; ++a) axis[ix[a]] = static_cast<signed char>(a);
      std::size_t i = 0;
      walkAscii(path, el, cur, [&](const char* b, const char* e) {
        Eigen::Vector3f& q = out.points[i++];
        const char* c = b;
        for (int k = 0; k <= last; ++k) {
          while (c < e && isSpace(*c)) ++c;
          const char* t = c;
          while (c < e && !isSpace(*c)) ++c;
          if (t == c) throw InputError(path, "a vertex line ends before its x, y and z", cur.line);
          if (axis[k] >= 0) q[axis[k]] = asciiCoordinate(path, t, c, el.properties[k].type == PlyType::Float64, cur.line);
        }
      });
      haveVertices = true;
    } else if (el.name == "camera" && !haveCamera) {
      Eigen::Matrix<double, 12, 1> cam = Eigen::Matrix<double, 12, 1>::Zero();
      bool first = true;
      walkAscii(path, el, cur, [&](const char* b, const char* e) {
        if (!first || el.hasLists()) return;
        first = false;
        splitWords(b, e, words);
        for (int k = 0; k < 12; ++k) {
          const int i = el.find(kCameraNames[k]);
          if (i < 0) continue;
          if (static_cast<std::size_t>(i) >= words.size() || !parseWord(words[i], cam[k])) {
            throw InputError(path, std::string("the camera's ") + kCameraNames[k] + " is not a number", cur.line);
          }
        }
      });
      if (el.count > 0) out.viewpoint = poseFromCamera(path, cam);
      haveCamera = true;
    } else {
      walkAscii(path, el, cur, [](const char*, const char*) {});
    }
  }
  if (!haveVertices) throw InputError(path, "the PLY file has no vertex element");
  return out;
}

std::string plyHeader(std::size_t vertices, PlyEncoding encoding, bool camera) {
  std::string s = std::string("ply\nformat ") + plyEncodingName(encoding) + " 1.0\ncomment voxnav point cloud\nelement vertex " +
                  std::to_string(vertices) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (camera) {
    s += "element camera 1\n";
    for (const char* n : kCameraNames) s += std::string("property float ") + n + "\n";
    s += "property float focal\nproperty float scalex\nproperty float scaley\nproperty float centerx\nproperty float centery\n"
         "property int viewportx\nproperty int viewporty\nproperty float k1\nproperty float k2\n";
  }
  return s + "end_header\n";
}

/// Appends float values in the file's encoding.
void appendPlyFloats(std::string& out, const float* v, std::size_t n, PlyEncoding encoding) {
  for (std::size_t k = 0; k < n; ++k) {
    if (encoding == PlyEncoding::Ascii) {
      if (k) out += ' ';
      appendNumber(out, v[k]);
    } else {
      char b[4];
      std::memcpy(b, &v[k], 4);
      if (encoding == PlyEncoding::BinaryBigEndian) std::reverse(b, b + 4);
      out.append(b, 4);
    }
  }
  if (encoding == PlyEncoding::Ascii) out += '\n';
}

}  // namespace

OrganisedCloud readPly(const std::string& path) {
  const MappedFile file(path);
  const PlyHeader h = parsePlyHeader(path, file.data(), file.size());
  const char* p = file.data() + h.dataOffset;
  const char* end = file.data() + file.size();
  return h.encoding == PlyEncoding::Ascii ? readPlyAscii(path, h, p, end) : readPlyBinary(path, h, p, end);
}

void writePly(const std::string& path, const CloudSource& cloud, PlyEncoding encoding, bool camera) {
  const std::size_t n = cloud.size();
  std::size_t vertices = n;
  if (cloud.finiteOnly) vertices = static_cast<std::size_t>(std::count_if(cloud.points, cloud.points + n, [](const Eigen::Vector3f& q) { return q.allFinite(); }));
  writeAtomically(path, [&](const std::string& temp) {
    FileSink out(temp, path);
    out.write(plyHeader(vertices, encoding, camera));
    if (encoding == PlyEncoding::BinaryLittleEndian && vertices == n) {
      out.write(cloud.points, n * sizeof(Eigen::Vector3f));
    } else if (encoding == PlyEncoding::Ascii) {
      std::string chunk;
      chunk.reserve(kWriteChunk + 256);
      for (std::size_t i = 0; i < n; ++i) {
        if (cloud.finiteOnly && !cloud.points[i].allFinite()) continue;
        appendPlyFloats(chunk, cloud.points[i].data(), 3, encoding);
        if (chunk.size() >= kWriteChunk) out.write(chunk), chunk.clear();
      }
      out.write(chunk);
    } else {
      // The points' 32-bit words, swapped for big-endian, in chunks.
      const bool swap = encoding == PlyEncoding::BinaryBigEndian;
      std::vector<std::uint32_t> chunk;
      chunk.reserve(kWriteChunk / 4 + 3);
      for (std::size_t i = 0; i < n; ++i) {
        if (cloud.finiteOnly && !cloud.points[i].allFinite()) continue;
        std::uint32_t w[3];
        std::memcpy(w, cloud.points[i].data(), 12);
        for (std::uint32_t v : w) chunk.push_back(swap ? __builtin_bswap32(v) : v);
        if (chunk.size() * 4 >= kWriteChunk) out.write(chunk.data(), chunk.size() * 4), chunk.clear();
      }
      out.write(chunk.data(), chunk.size() * 4);
    }
    if (camera) {
      // view_p, the rotation's rows, focal, scale, centre (0), viewport (vertices x 1), k1 k2 (0).
      const Eigen::Matrix3f r = cloud.pose.orientation.normalized().toRotationMatrix().cast<float>();
      const Eigen::Vector3f t = cloud.pose.position.cast<float>();
      const float head[17] = {t.x(), t.y(), t.z(), r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2),
                              r(2, 0), r(2, 1), r(2, 2), 0, 0, 0, 0, 0};
      const float tail[2] = {0, 0};
      std::string rec;
      appendPlyFloats(rec, head, 17, encoding);
      const std::int32_t viewport[2] = {static_cast<std::int32_t>(vertices), 1};
      if (encoding == PlyEncoding::Ascii) {
        rec.back() = ' ';
        rec += std::to_string(viewport[0]) + " 1 ";
      } else {
        for (std::int32_t v : viewport) {
          char b[4];
          std::memcpy(b, &v, 4);
          if (encoding == PlyEncoding::BinaryBigEndian) std::reverse(b, b + 4);
          rec.append(b, 4);
        }
      }
      appendPlyFloats(rec, tail, 2, encoding);
      out.write(rec);
    }
    out.close();
  });
}

}  // namespace detail
}  // namespace voxnav::io
