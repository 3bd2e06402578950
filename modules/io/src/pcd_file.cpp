// PCD files (PCL's Point Cloud Data format, v0.7) read and written by our own code at disk speed.
//
// Why not PCL: its reader converts every file through the generic pcl::PCLPointCloud2 (a copy of
// the data, then a per-field, per-point copy out) and its ASCII path goes through
// std::istringstream per value: 19 MB/s on a 78 MB organised scan. Here a file is mapped once
// (file_bytes.h) and parsed in place:
//  - the header (FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA) is parsed
//    line by line; any field layout is accepted, x y z must be F4 or F8 (their first element
//    when COUNT > 1), every other field is skipped with its size;
//  - the size the header declares is checked against the file's size before anything is
//    allocated (binary: POINTS x point size bytes must follow the header; binary_compressed: the
//    compressed size must fit, and the uncompressed size must match the fields and lie within
//    LZF's largest expansion of the compressed bytes; ascii: two bytes a value at least), and the
//    memory budget (core/memory.h) is asked for the result;
//  - DATA binary: x y z F4 at offsets 0, 4, 8 of a 12-byte point is PointSet's own layout: one
//    memcpy; any other layout is a strided copy; binary_compressed: PCL's lzfDecompress, then
//    the fields are stored one after the other (all x, all y, ...), copied from their columns;
//    ascii: std::from_chars per value, straight from the mapped bytes, "nan" kept.
// Writing builds the header, then: binary points without normals go to the file straight from
// the PointSet (no copy); with normals, in 4 MB interleaved chunks; binary_compressed transposes
// the fields into one buffer and compresses it with PCL's lzfCompress (the format's own codec, so
// PCL reads it); ascii formats numbers with std::to_chars in their shortest exact form, so a
// file reads back bit-identically. The VIEWPOINT is written with the pose's doubles exactly.
//
// Cost: reading O(file size), one copy into the PointSet (plus the decompressed buffer for
// binary_compressed); writing O(points), no copy for binary xyz.

#include "cloud_codec.h"

#include <pcl/io/lzf.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>
#include <voxnav/io/atomic_file.h>

#include "file_bytes.h"

namespace voxnav::io {

const char* pcdEncodingName(PcdEncoding encoding) {
  switch (encoding) {
    case PcdEncoding::Ascii: return "ascii";
    case PcdEncoding::Binary: return "binary";
    case PcdEncoding::BinaryCompressed: return "binary_compressed";
  }
  return "?";
}

namespace detail {
namespace {

/// LZF writes a back reference of up to 264 bytes in 3 bytes: no valid stream expands more than
/// 88 times (100 here, with slack for the literal runs' overhead).
constexpr std::uint64_t kLzfMaxExpansion = 100;

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  std::uint32_t count = 1;
  std::size_t offset = 0;  ///< in the interleaved point
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::size_t stride = 0;          ///< bytes per point
  std::size_t valuesPerPoint = 0;  ///< numbers per point (sum of COUNT)
  std::uint64_t width = 0, height = 1, points = 0;
  Pose viewpoint;
  PcdEncoding encoding = PcdEncoding::Binary;
  std::size_t dataOffset = 0;  ///< first byte after the DATA line
  int dataLine = 0;            ///< the DATA line's number
  int xyz[3] = {-1, -1, -1};   ///< indices into fields
};

template <typename T>
bool parseAll(const std::vector<std::string_view>& w, std::vector<T>& out) {
  out.assign(w.size() - 1, T{});
  for (std::size_t i = 1; i < w.size(); ++i) {
    if (!parseWord(w[i], out[i - 1])) return false;
  }
  return true;
}

PcdHeader parsePcdHeader(const std::string& path, const char* data, std::size_t size) {
  PcdHeader h;
  LineCursor cur{data, data + size};
  std::vector<std::string_view> w;
  std::vector<int> sizes;
  std::vector<std::uint32_t> counts;
  std::vector<std::string_view> types;
  bool haveFields = false, havePoints = false, haveWidth = false, haveSize = false, haveType = false, haveCount = false;
  const char* b;
  const char* e;
  for (;;) {
    if (!cur.next(b, e)) throw InputError(path, "not a PCD file: no DATA line in the header");
    splitWords(b, e, w);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string_view key = w[0];
    auto bad = [&](const std::string& why) { throw InputError(path, why, cur.line); };
    auto one = [&](std::uint64_t& v) {
      if (w.size() != 2 || !parseWord(w[1], v)) bad(std::string(key) + " must be one non-negative integer");
    };
    if (key == "VERSION") continue;
    if (key == "FIELDS") {
      h.fields.clear();
      for (std::size_t i = 1; i < w.size(); ++i) h.fields.push_back(PcdField{std::string(w[i])});
      haveFields = true;
    } else if (key == "SIZE") {
      if (!parseAll(w, sizes)) bad("SIZE must list integers");
      haveSize = true;
    } else if (key == "TYPE") {
      types.assign(w.begin() + 1, w.end());
      haveType = true;
    } else if (key == "COUNT") {
      if (!parseAll(w, counts)) bad("COUNT must list non-negative integers");
      haveCount = true;
    } else if (key == "WIDTH") {
      one(h.width);
      haveWidth = true;
    } else if (key == "HEIGHT") {
      one(h.height);
    } else if (key == "POINTS") {
      one(h.points);
      havePoints = true;
    } else if (key == "VIEWPOINT") {
      std::vector<double> v;
      if (w.size() != 8 || !parseAll(w, v)) bad("VIEWPOINT must be 7 numbers: tx ty tz qw qx qy qz");
      h.viewpoint.position = Eigen::Vector3d(v[0], v[1], v[2]);
      h.viewpoint.orientation = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
      if (!h.viewpoint.position.allFinite() || !h.viewpoint.orientation.coeffs().allFinite() ||
          h.viewpoint.orientation.norm() < 1e-6) {
        bad("VIEWPOINT must be finite with a non-zero quaternion");
      }
      h.viewpoint.orientation.normalize();
    } else if (key == "DATA") {
      if (!haveFields || !havePoints) bad("not a PCD file: the header lacks FIELDS or POINTS");
      const std::string_view enc = w.size() > 1 ? w[1] : std::string_view();
      if (enc == "ascii") h.encoding = PcdEncoding::Ascii;
      else if (enc == "binary") h.encoding = PcdEncoding::Binary;
      else if (enc == "binary_compressed") h.encoding = PcdEncoding::BinaryCompressed;
      else bad("unknown DATA encoding '" + std::string(enc.substr(0, 40)) + "' (expected ascii, binary or binary_compressed)");
      h.dataOffset = static_cast<std::size_t>(cur.pos - data);
      h.dataLine = cur.line;
      break;
    } else {
      bad("not a PCD file: unexpected header line '" + std::string(b, static_cast<std::size_t>(std::min<std::ptrdiff_t>(e - b, 40))) + "'");
    }
  }
  const std::size_t nf = h.fields.size();
  if (nf == 0 || !haveSize || !haveType || sizes.size() != nf || types.size() != nf || (haveCount && counts.size() != nf)) {
    throw InputError(path, "FIELDS, SIZE, TYPE and COUNT must list one entry per field");
  }
  for (std::size_t i = 0; i < nf; ++i) {
    PcdField& f = h.fields[i];
    f.size = sizes[i];
    f.type = types[i].size() == 1 ? types[i][0] : '?';
    f.count = haveCount ? counts[i] : 1;
    const bool sizeOk = f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8;
    if (!sizeOk || (f.type != 'F' && f.type != 'I' && f.type != 'U') || (f.type == 'F' && f.size < 4)) {
      throw InputError(path, "field '" + f.name + "' has an unsupported SIZE/TYPE (" + std::to_string(f.size) + " " +
                                 std::string(types[i].substr(0, 8)) + ")");
    }
    if (f.count < 1 || f.count > (1u << 20)) throw InputError(path, "field '" + f.name + "' has a COUNT out of range");
    f.offset = h.stride;
    h.stride += static_cast<std::size_t>(f.size) * f.count;
    h.valuesPerPoint += f.count;
    for (int a = 0; a < 3; ++a) {
      if (f.name == std::string(1, static_cast<char>('x' + a))) h.xyz[a] = static_cast<int>(i);
    }
  }
  for (int a = 0; a < 3; ++a) {
    const std::string name(1, static_cast<char>('x' + a));
    if (h.xyz[a] < 0) throw InputError(path, "the point cloud has no '" + name + "' field");
    if (h.fields[h.xyz[a]].type != 'F') throw InputError(path, "the '" + name + "' field is not float or double");
  }
  if (!haveWidth) h.width = h.points, h.height = 1;
  const auto maxInt = static_cast<std::uint64_t>(std::numeric_limits<int>::max());
  if (h.width > maxInt || h.height > maxInt) throw InputError(path, "the cloud's WIDTH or HEIGHT is too large");
  if (h.width * h.height != h.points) {
    throw InputError(path, "WIDTH x HEIGHT (" + std::to_string(h.width) + " x " + std::to_string(h.height) +
                               ") is not POINTS (" + std::to_string(h.points) + ")");
  }
  return h;
}

template <typename T>
float coordinateAt(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return static_cast<float>(v);
}

using CoordinateReader = float (*)(const char*);
CoordinateReader coordinateReader(const PcdField& f) { return f.size == 4 ? coordinateAt<float> : coordinateAt<double>; }

/// Interleaved points (DATA binary) into `out`.
void copyInterleaved(const PcdHeader& h, const char* data, PointSet& out) {
  const PcdField& fx = h.fields[h.xyz[0]];
  const PcdField& fy = h.fields[h.xyz[1]];
  const PcdField& fz = h.fields[h.xyz[2]];
  const std::size_t n = out.size();
  if (n == 0) return;  // (an empty vector's data() may be null, which memcpy must not get)
  if (h.stride == sizeof(Eigen::Vector3f) && fx.size == 4 && fy.size == 4 && fz.size == 4 && fx.offset == 0 &&
      fy.offset == 4 && fz.offset == 8) {
    std::memcpy(static_cast<void*>(out.data()), data, n * sizeof(Eigen::Vector3f));
    return;
  }
  const CoordinateReader rx = coordinateReader(fx), ry = coordinateReader(fy), rz = coordinateReader(fz);
  for (std::size_t i = 0; i < n; ++i) {
    const char* p = data + i * h.stride;
    out[i] = Eigen::Vector3f(rx(p + fx.offset), ry(p + fy.offset), rz(p + fz.offset));
  }
}

/// Field-after-field points (decompressed DATA binary_compressed) into `out`.
void copyColumns(const PcdHeader& h, const char* data, PointSet& out) {
  const std::size_t n = out.size();
  for (int a = 0; a < 3; ++a) {
    const PcdField& f = h.fields[h.xyz[a]];
    const std::size_t step = static_cast<std::size_t>(f.size) * f.count;
    const char* column = data + f.offset * n;  // the fields before it, all points each
    if (f.size == 4 && f.count == 1) {
      for (std::size_t i = 0; i < n; ++i) std::memcpy(&out[i][a], column + 4 * i, 4);
    } else {
      const CoordinateReader r = coordinateReader(f);
      for (std::size_t i = 0; i < n; ++i) out[i][a] = r(column + i * step);
    }
  }
}

void parseAscii(const std::string& path, const PcdHeader& h, const char* begin, const char* end, PointSet& out) {
  // What each number of a line is: -1 skipped, else the axis; and whether it is a double.
  std::vector<signed char> axis(h.valuesPerPoint, -1);
  std::vector<char> isDouble(h.valuesPerPoint, 0);
  for (std::size_t f = 0, v = 0; f < h.fields.size(); v += h.fields[f].count, ++f) {
    for (int a = 0; a < 3; ++a) {
      if (h.xyz[a] == static_cast<int>(f)) axis[v] = static_cast<signed char>(a), isDouble[v] = h.fields[f].size == 8;
    }
  }
  LineCursor cur{begin, end, h.dataLine};
  const char* b;
  const char* e;
  std::size_t i = 0;
  const std::size_t n = out.size();
  while (i < n) {
    if (!cur.next(b, e)) {
      throw InputError(path, "the file ends after " + std::to_string(i) + " of " + std::to_string(n) + " points (truncated?)",
                       cur.line);
    }
    const char* p = b;
    while (p < e && isSpace(*p)) ++p;
    if (p == e) continue;  // a blank line
    float xyz[3] = {0, 0, 0};
    for (std::size_t v = 0; v < h.valuesPerPoint; ++v) {
      while (p < e && isSpace(*p)) ++p;
      const char* t = p;
      while (p < e && !isSpace(*p)) ++p;
      if (t == p) {
        throw InputError(path, "expected " + std::to_string(h.valuesPerPoint) + " numbers, got " + std::to_string(v), cur.line);
      }
      if (axis[v] < 0) continue;
      if (*t == '+') ++t;
      std::from_chars_result r;
      if (isDouble[v]) {
        double d = 0;
        r = std::from_chars(t, p, d);
        xyz[axis[v]] = static_cast<float>(d);
      } else {
        r = std::from_chars(t, p, xyz[axis[v]]);
      }
      if (r.ec != std::errc() || r.ptr != p) {
        throw InputError(path, "not a number: '" + std::string(t, static_cast<std::size_t>(std::min<std::ptrdiff_t>(p - t, 40))) + "'",
                         cur.line);
      }
    }
    while (p < e && isSpace(*p)) ++p;
    if (p != e) throw InputError(path, "more than the " + std::to_string(h.valuesPerPoint) + " numbers of a point", cur.line);
    out[i++] = Eigen::Vector3f(xyz[0], xyz[1], xyz[2]);
  }
}

std::string pcdHeader(const CloudSource& c, std::size_t width, std::size_t height, PcdEncoding encoding) {
  const bool normals = c.normals != nullptr;
  std::string s = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";
  s += normals ? "FIELDS x y z normal_x normal_y normal_z curvature\nSIZE 4 4 4 4 4 4 4\nTYPE F F F F F F F\nCOUNT 1 1 1 1 1 1 1\n"
               : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  s += "WIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) + "\nVIEWPOINT";
  const Eigen::Quaterniond q = c.pose.orientation.normalized();
  for (double v : {c.pose.position.x(), c.pose.position.y(), c.pose.position.z(), q.w(), q.x(), q.y(), q.z()}) {
    s += ' ';
    appendNumber(s, v);
  }
  s += "\nPOINTS " + std::to_string(width * height) + "\nDATA " + pcdEncodingName(encoding) + "\n";
  return s;
}

/// The values of point i, field after field (x y z [normal_x normal_y normal_z curvature]).
void pointValues(const CloudSource& c, std::size_t i, float* v) {
  v[0] = c.points[i].x(), v[1] = c.points[i].y(), v[2] = c.points[i].z();
  if (c.normals) v[3] = c.normals[i].x(), v[4] = c.normals[i].y(), v[5] = c.normals[i].z(), v[6] = 0.0f;
}

void writePcdBody(FileSink& out, const CloudSource& c, PcdEncoding encoding) {
  const std::size_t n = c.size();
  const std::size_t nv = c.normals ? 7 : 3;
  if (encoding == PcdEncoding::Binary && !c.normals) {
    out.write(c.points, n * sizeof(Eigen::Vector3f));
    return;
  }
  if (encoding == PcdEncoding::Binary) {
    std::vector<float> chunk;
    chunk.reserve(kWriteChunk / sizeof(float));
    for (std::size_t i = 0; i < n; ++i) {
      float v[7];
      pointValues(c, i, v);
      chunk.insert(chunk.end(), v, v + nv);
      if (chunk.size() * sizeof(float) >= kWriteChunk) out.write(chunk.data(), chunk.size() * sizeof(float)), chunk.clear();
    }
    out.write(chunk.data(), chunk.size() * sizeof(float));
    return;
  }
  if (encoding == PcdEncoding::Ascii) {
    std::string text;
    text.reserve(kWriteChunk + 256);
    for (std::size_t i = 0; i < n; ++i) {
      float v[7];
      pointValues(c, i, v);
      for (std::size_t k = 0; k < nv; ++k) {
        if (k) text += ' ';
        appendNumber(text, v[k]);
      }
      text += '\n';
      if (text.size() >= kWriteChunk) out.write(text), text.clear();
    }
    out.write(text);
    return;
  }
  // binary_compressed: [compressed size][uncompressed size] (uint32) and the LZF bytes of the
  // fields one after the other.
  const std::size_t raw = checkedBytes(n, nv * sizeof(float), "binary_compressed PCD");
  if (raw > std::numeric_limits<unsigned int>::max() / 2) {
    throw std::invalid_argument("binary_compressed PCD: " + std::to_string(raw) + " bytes of points exceed LZF's 32-bit sizes");
  }
  std::unique_ptr<float[]> columns(new float[n * nv]);
  for (std::size_t i = 0; i < n; ++i) {
    float v[7];
    pointValues(c, i, v);
    for (std::size_t k = 0; k < nv; ++k) columns[k * n + i] = v[k];
  }
  const std::size_t capacity = raw + raw / 16 + 64;  // LZF's worst case: 1 byte per 32 literals
  std::unique_ptr<char[]> packed(new char[capacity + 8]);
  const unsigned int size = raw == 0 ? 0
                                     : pcl::lzfCompress(columns.get(), static_cast<unsigned int>(raw), packed.get() + 8,
                                                        static_cast<unsigned int>(capacity));
  if (raw > 0 && size == 0) throw std::runtime_error("binary_compressed PCD: LZF compression failed");
  const auto rawSize = static_cast<std::uint32_t>(raw);
  std::memcpy(packed.get(), &size, 4);
  std::memcpy(packed.get() + 4, &rawSize, 4);
  out.write(packed.get(), size + 8);
}

/// The header of PcdStreamWriter's files: a fixed size, the first comment padded with blanks.
constexpr std::size_t kStreamHeaderBytes = 512;

}  // namespace

void writePcd(const std::string& path, const CloudSource& cloud, PcdEncoding encoding) {
  writeAtomically(path, [&](const std::string& temp) {
    FileSink out(temp, path);
    out.write(pcdHeader(cloud, cloud.width, cloud.height, encoding));
    writePcdBody(out, cloud, encoding);
    out.close();
  });
}

OrganisedCloud readPcd(const std::string& path) {
  const MappedFile file(path);
  const PcdHeader h = parsePcdHeader(path, file.data(), file.size());
  const char* data = file.data() + h.dataOffset;
  const std::size_t avail = file.size() - h.dataOffset;
  const std::uint64_t n = h.points;
  if (h.stride > 0 && n > std::numeric_limits<std::uint64_t>::max() / h.stride) {
    throw InputError(path, "the header declares more data than any file holds");
  }
  const std::uint64_t bytes = n * h.stride;
  std::unique_ptr<char[]> inflated;
  if (h.encoding == PcdEncoding::Binary) {
    if (bytes > avail) {
      throw InputError(path, "the header declares " + std::to_string(n) + " points of " + std::to_string(h.stride) + " bytes (" +
                                 std::to_string(bytes) + " bytes), the file holds " + std::to_string(avail) +
                                 " after its header (truncated?)");
    }
  } else if (h.encoding == PcdEncoding::BinaryCompressed) {
    std::uint32_t packed = 0, raw = 0;
    if (avail < 8) throw InputError(path, "the binary_compressed data ends before its sizes (truncated?)");
    std::memcpy(&packed, data, 4);
    std::memcpy(&raw, data + 4, 4);
    if (packed > avail - 8) {
      throw InputError(path, "the compressed data is " + std::to_string(packed) + " bytes, the file holds " +
                                 std::to_string(avail - 8) + " (truncated?)");
    }
    if (raw != bytes) {
      throw InputError(path, "the compressed data unpacks to " + std::to_string(raw) + " bytes, the fields make " +
                                 std::to_string(bytes) + " (corrupt header?)");
    }
    if (raw > static_cast<std::uint64_t>(packed) * kLzfMaxExpansion + 64) {
      throw InputError(path, std::to_string(packed) + " compressed bytes cannot unpack to " + std::to_string(raw) + " (corrupt header)");
    }
    requireMemory(raw, "the decompressed points of " + path);
    inflated.reset(new char[raw + 1]);
    if (raw > 0 && pcl::lzfDecompress(data + 8, packed, inflated.get(), raw) != raw) {
      throw InputError(path, "the LZF-compressed point data is damaged");
    }
  } else if (n > 0 && n > (avail + 1) / (2 * h.valuesPerPoint)) {  // "0 0 0\n": two bytes a number
    throw InputError(path, "the header declares " + std::to_string(n) + " points, more than the " + std::to_string(avail) +
                               " bytes after it can hold (truncated?)");
  }

  OrganisedCloud out;
  out.width = static_cast<int>(h.width);
  out.height = static_cast<int>(h.height);
  out.viewpoint = h.viewpoint;
  requireMemory(checkedBytes(n, sizeof(Eigen::Vector3f), "points"), "the points of " + path);
  resizeOnHugePages(out.points, n);
  if (h.encoding == PcdEncoding::Binary) copyInterleaved(h, data, out.points);
  else if (h.encoding == PcdEncoding::BinaryCompressed) copyColumns(h, inflated.get(), out.points);
  else parseAscii(path, h, data, data + avail, out.points);
  return out;
}

}  // namespace detail

struct PcdStreamWriter::Impl {
  AtomicFile file;
  detail::FileSink sink;
  std::size_t count = 0;
  std::vector<Eigen::Vector3f> chunk;
  explicit Impl(const std::string& path) : file(path), sink(file.tempPath(), path) {}
};

PcdStreamWriter::PcdStreamWriter(const std::string& path) : impl_(std::make_unique<Impl>(path)) {
  impl_->sink.write(std::string(detail::kStreamHeaderBytes, ' '));
}

PcdStreamWriter::~PcdStreamWriter() = default;

void PcdStreamWriter::append(const PointSet& points) {
  auto& chunk = impl_->chunk;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    chunk.push_back(p);
    if (chunk.size() * sizeof(p) >= detail::kWriteChunk) {
      impl_->sink.write(chunk.data(), chunk.size() * sizeof(p));
      impl_->count += chunk.size();
      chunk.clear();
    }
  }
  impl_->sink.write(chunk.data(), chunk.size() * sizeof(Eigen::Vector3f));
  impl_->count += chunk.size();
  chunk.clear();
}

std::size_t PcdStreamWriter::count() const { return impl_->count; }

void PcdStreamWriter::close() {
  detail::CloudSource none;
  std::string header = detail::pcdHeader(none, impl_->count, 1, PcdEncoding::Binary);
  // Pad the first comment line (before its newline) to the reserved size.
  header.insert(header.find('\n'), detail::kStreamHeaderBytes - header.size(), ' ');
  impl_->sink.writeAt(0, header.data(), header.size());
  impl_->sink.close();
  impl_->file.commit();
}

}  // namespace voxnav::io
