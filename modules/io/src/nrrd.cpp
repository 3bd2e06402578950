// NRRD reading and writing of dense grids.
//
// What: the attached-header NRRD format (teem.sourceforge.net/nrrd/format.html) restricted to
// what a voxnav grid is: 3-D, axis-aligned cubic voxels, scalar uint8/uint16/uint32/float,
// raw or gzip encoding. The header is text, "field: value" and "key:=value" lines ended by an
// empty line; the data follows immediately, x fastest (NRRD's axis 0 is the fastest, as ours).
//
// How: the header is read line by line (lines are capped at 64 KiB so a binary file is refused
// quickly) and validated completely before anything is allocated; then the grid is constructed,
// which applies the memory budget, and only then is data read. Raw data is read with one fread
// straight into the grid and written with one fwrite straight from it (no second copy). Gzip data
// is streamed through zlib in 256 KiB chunks, inflating straight into the grid's storage and
// deflating from it, so the only extra memory is the chunk buffer. Big-endian files are swapped
// in place after reading. Numbers are printed in the shortest form that parses back to the same
// double (std::to_chars), and parsed with std::from_chars, which ignores the C locale. NRRD's
// space origin is the centre of sample 0 and ours the corner of voxel 0, half a voxel apart;
// as (corner + h) - h is not always the corner again in floating point, the exact corner is also
// written as the key voxnav_grid_origin and preferred on reading while it agrees (nrrd.h).
//
// Cost: O(header) to parse; data is one pass, bounded by the disk or page cache for raw and by
// zlib for gzip. Gzip uses level 1: on the office model of bench/bench_nrrd.cpp (68.6 MB) it
// writes 1.6 MB at about 560 MB/s, where level 6 writes 0.37 MB at about 300 MB/s; float fields,
// which compress far less, gain more from the faster level. Reading is dominated by allocating
// and zero-filling the grid (DenseGrid) and by inflate.

#include <voxnav/io/nrrd.h>

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <vector>

#include <voxnav/core/errors.h>
#include <voxnav/io/atomic_file.h>

#include "coordinates.h"
#include "text_numbers.h"

#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__)
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "voxnav's NRRD code assumes a little-endian host");
#endif

namespace voxnav::io {

const char* scalarTypeName(ScalarType type) {
  switch (type) {
    case ScalarType::UInt8: return "uint8";
    case ScalarType::UInt16: return "uint16";
    case ScalarType::UInt32: return "uint32";
    case ScalarType::Float32: return "float";
  }
  return "?";
}

std::size_t scalarTypeSize(ScalarType type) {
  switch (type) {
    case ScalarType::UInt8: return 1;
    case ScalarType::UInt16: return 2;
    case ScalarType::UInt32: return 4;
    case ScalarType::Float32: return 4;
  }
  return 0;
}

const char* nrrdEncodingName(NrrdEncoding encoding) { return encoding == NrrdEncoding::Raw ? "raw" : "gzip"; }

namespace {

constexpr std::size_t kChunk = 256 * 1024;
constexpr std::size_t kMaxLine = 64 * 1024;
constexpr int kGzipLevel = 1;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// ---------------------------------------------------------------- text helpers

using detail::trim;

std::vector<std::string> splitWords(const std::string& s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    if (i >= s.size()) break;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
    out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::optional<double> parseDouble(std::string s) {
  s = trim(s);
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  double v = 0.0;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  if (s.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long long> parseInteger(const std::string& s) {
  long long v = 0;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  if (s.empty() || r.ec != std::errc() || r.ptr != end) return std::nullopt;
  return v;
}

std::string formatDouble(double v) {
  if (v == 0.0) return "0";  // also for -0
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

std::string formatVector(double x, double y, double z) {
  return "(" + formatDouble(x) + "," + formatDouble(y) + "," + formatDouble(z) + ")";
}

// "(a,b,c)" -> the three numbers.
std::optional<Eigen::Vector3d> parseVector(const std::string& text) {
  const std::string s = trim(text);
  if (s.size() < 2 || s.front() != '(' || s.back() != ')') return std::nullopt;
  const std::string inner = s.substr(1, s.size() - 2);
  Eigen::Vector3d v;
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t comma = inner.find(',', start);
    if ((k < 2) != (comma != std::string::npos)) return std::nullopt;
    const auto d = parseDouble(inner.substr(start, k < 2 ? comma - start : std::string::npos));
    if (!d) return std::nullopt;
    v[k] = *d;
    start = comma + 1;
  }
  return v;
}

// "(a,b,c) (d,e,f) none ..." -> the vectors (nullopt for "none"); false when malformed.
bool parseVectorList(const std::string& text, std::vector<std::optional<Eigen::Vector3d>>& out) {
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    if (i >= text.size()) break;
    if (text.compare(i, 4, "none") == 0) {
      out.emplace_back(std::nullopt);
      i += 4;
      continue;
    }
    if (text[i] != '(') return false;
    const std::size_t close = text.find(')', i);
    if (close == std::string::npos) return false;
    const auto v = parseVector(text.substr(i, close - i + 1));
    if (!v) return false;
    out.emplace_back(*v);
    i = close + 1;
  }
  return true;
}

std::string escapeValue(const std::string& v) {
  std::string out;
  out.reserve(v.size());
  for (char c : v) {
    if (c == '\\') out += "\\\\";
    else if (c == '\n') out += "\\n";
    else out += c;
  }
  return out;
}

std::string unescapeValue(const std::string& v) {
  std::string out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] == '\\' && i + 1 < v.size() && (v[i + 1] == '\\' || v[i + 1] == 'n')) {
      out += v[i + 1] == 'n' ? '\n' : '\\';
      ++i;
    } else {
      out += v[i];
    }
  }
  return out;
}

// ---------------------------------------------------------------- header parsing

std::optional<ScalarType> supportedType(const std::string& t) {
  static const std::pair<const char*, ScalarType> names[] = {
      {"uchar", ScalarType::UInt8},           {"unsigned char", ScalarType::UInt8},
      {"uint8", ScalarType::UInt8},           {"uint8_t", ScalarType::UInt8},
      {"ushort", ScalarType::UInt16},         {"unsigned short", ScalarType::UInt16},
      {"unsigned short int", ScalarType::UInt16}, {"uint16", ScalarType::UInt16},
      {"uint16_t", ScalarType::UInt16},       {"uint", ScalarType::UInt32},
      {"unsigned int", ScalarType::UInt32},   {"uint32", ScalarType::UInt32},
      {"uint32_t", ScalarType::UInt32},       {"float", ScalarType::Float32},
  };
  for (const auto& [name, type] : names) {
    if (t == name) return type;
  }
  return std::nullopt;
}

bool knownUnsupportedType(const std::string& t) {
  static const char* names[] = {"signed char", "int8", "int8_t", "short", "short int", "signed short",
                                "signed short int", "int16", "int16_t", "int", "signed int", "int32",
                                "int32_t", "longlong", "long long", "long long int", "signed long long",
                                "signed long long int", "int64", "int64_t", "ulonglong",
                                "unsigned long long", "unsigned long long int", "uint64", "uint64_t",
                                "double", "block"};
  return std::find_if(std::begin(names), std::end(names), [&](const char* n) { return t == n; }) !=
         std::end(names);
}

bool knownSpace(const std::string& s) {
  static const char* names[] = {"right-anterior-superior", "RAS", "left-anterior-superior", "LAS",
                                "left-posterior-superior", "LPS", "scanner-xyz", "3D-right-handed",
                                "3D-left-handed"};
  return std::find_if(std::begin(names), std::end(names), [&](const char* n) { return s == n; }) !=
         std::end(names);
}

struct ParsedHeader {
  NrrdInfo info;
  int typeLine = 0;
};

const char* kAxisAligned = "voxnav needs axis-aligned cubic voxels: (s,0,0) (0,s,0) (0,0,s) with s > 0";

// Reads one line (without '\n' and a trailing '\r'). Returns false at end of file before any byte.
// The first line is the magic: a longer one means this is not a NRRD file, said at once.
bool readLine(std::FILE* f, std::string& line, const std::string& path, int lineNo) {
  line.clear();
  int c = 0;
  bool any = false;
  while ((c = std::getc(f)) != EOF) {
    any = true;
    if (c == '\n') break;
    line += static_cast<char>(c);
    if (lineNo == 1 && line.size() > 16) {
      throw InputError(path, "not a NRRD file (the first line is not the magic NRRD000x)", 1);
    }
    if (line.size() > kMaxLine) {
      throw InputError(path, "header line longer than " + std::to_string(kMaxLine) + " bytes (is this a NRRD file?)",
                       lineNo);
    }
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return any;
}

ParsedHeader parseHeader(std::FILE* f, const std::string& path) {
  std::string line;
  int lineNo = 1;
  if (!readLine(f, line, path, lineNo)) throw InputError(path, "not a NRRD file (the file is empty)");
  if (line.size() != 8 || line.compare(0, 4, "NRRD") != 0) {
    throw InputError(path, "not a NRRD file (the first line is not the magic NRRD000x)", 1);
  }
  if (line.compare(0, 7, "NRRD000") != 0 || line[7] < '1' || line[7] > '5') {
    throw InputError(path, "unsupported NRRD version '" + line + "' (voxnav reads NRRD0001 to NRRD0005)", 1);
  }

  ParsedHeader h;
  NrrdInfo& info = h.info;
  std::optional<ScalarType> type;
  std::optional<int> dimension;
  std::optional<Eigen::Vector3i> sizes;
  std::optional<NrrdEncoding> encoding;
  std::optional<bool> bigEndian;
  std::vector<std::optional<Eigen::Vector3d>> directions;
  int directionsLine = 0;
  std::optional<Eigen::Vector3d> spaceOrigin, spacings;
  int spacingsLine = 0;
  bool sawBlank = false;

  while (readLine(f, line, path, ++lineNo)) {
    if (line.empty()) {
      sawBlank = true;
      break;
    }
    if (line[0] == '#') continue;
    const std::size_t kv = line.find(":=");
    const std::size_t fd = line.find(": ");
    if (kv != std::string::npos && (fd == std::string::npos || kv < fd)) {
      const std::string key = line.substr(0, kv);
      if (key.empty()) throw InputError(path, "key/value line with an empty key", lineNo);
      info.keyValues[key] = unescapeValue(line.substr(kv + 2));
      continue;
    }
    if (fd == std::string::npos) {
      throw InputError(path, "expected 'field: value' or 'key:=value', found '" + line.substr(0, 80) + "'", lineNo);
    }
    const std::string field = line.substr(0, fd);
    const std::string value = trim(line.substr(fd + 2));

    if (field == "type") {
      type = supportedType(value);
      if (!type) {
        if (knownUnsupportedType(value)) {
          throw InputError(path, "unsupported type '" + value + "' (voxnav reads uint8, uint16, uint32 and float)",
                           lineNo);
        }
        throw InputError(path, "invalid type '" + value + "'", lineNo);
      }
      h.typeLine = lineNo;
    } else if (field == "dimension") {
      const auto d = parseInteger(value);
      if (!d) throw InputError(path, "invalid dimension '" + value + "'", lineNo);
      if (*d != 3) throw InputError(path, "dimension is " + value + "; voxnav reads 3-D grids", lineNo);
      dimension = 3;
    } else if (field == "sizes") {
      const auto words = splitWords(value);
      if (words.size() != 3) {
        throw InputError(path, "expected 3 sizes, found " + std::to_string(words.size()), lineNo);
      }
      Eigen::Vector3i s;
      for (int a = 0; a < 3; ++a) {
        const auto n = parseInteger(words[static_cast<std::size_t>(a)]);
        if (!n || *n < 1 || *n > INT_MAX) throw InputError(path, "invalid size '" + words[static_cast<std::size_t>(a)] + "'", lineNo);
        s[a] = static_cast<int>(*n);
      }
      sizes = s;
    } else if (field == "endian") {
      if (value == "little") bigEndian = false;
      else if (value == "big") bigEndian = true;
      else throw InputError(path, "invalid endian '" + value + "' (expected little or big)", lineNo);
    } else if (field == "encoding") {
      if (value == "raw") encoding = NrrdEncoding::Raw;
      else if (value == "gzip" || value == "gz") encoding = NrrdEncoding::Gzip;
      else if (value == "ascii" || value == "text" || value == "txt" || value == "hex" || value == "bzip2" ||
               value == "bz2")
        throw InputError(path, "unsupported encoding '" + value + "' (voxnav reads raw and gzip)", lineNo);
      else throw InputError(path, "invalid encoding '" + value + "'", lineNo);
    } else if (field == "space") {
      if (!knownSpace(value)) {
        throw InputError(path, "unsupported space '" + value + "' (voxnav reads 3-D spaces such as right-anterior-superior)",
                         lineNo);
      }
    } else if (field == "space dimension") {
      if (value != "3") throw InputError(path, "space dimension is " + value + "; voxnav needs 3", lineNo);
    } else if (field == "space directions") {
      directions.clear();
      if (!parseVectorList(value, directions)) {
        throw InputError(path, "invalid space directions '" + value + "'", lineNo);
      }
      directionsLine = lineNo;
    } else if (field == "space origin") {
      spaceOrigin = parseVector(value);
      if (!spaceOrigin) throw InputError(path, "invalid space origin '" + value + "'", lineNo);
    } else if (field == "spacings") {
      const auto words = splitWords(value);
      Eigen::Vector3d s;
      bool ok = words.size() == 3;
      for (int a = 0; ok && a < 3; ++a) {
        const auto d = parseDouble(words[static_cast<std::size_t>(a)]);
        ok = d.has_value();
        if (ok) s[a] = *d;
      }
      if (!ok) throw InputError(path, "invalid spacings '" + value + "' (expected 3 numbers)", lineNo);
      spacings = s;
      spacingsLine = lineNo;
    } else if (field == "data file" || field == "datafile") {
      throw InputError(path,
                       "detached data ('data file: " + value +
                           "') is not supported; voxnav reads .nrrd files with the data attached to the header",
                       lineNo);
    } else if (field == "line skip" || field == "lineskip" || field == "byte skip" || field == "byteskip") {
      if (value != "0") throw InputError(path, "'" + field + ": " + value + "' is not supported", lineNo);
    }
    // Other fields (kinds, content, centerings, space units, ...) do not change the data.
  }
  if (!sawBlank) {
    throw InputError(path,
                     "the header ends without the empty line that starts the data (a detached header? "
                     "voxnav reads .nrrd files with the data attached; .nhdr is not supported)");
  }
  const long offset = std::ftell(f);
  if (offset < 0) throw InputError(path, std::string("cannot read: ") + std::strerror(errno));
  info.dataOffset = static_cast<std::size_t>(offset);

  if (!type) throw InputError(path, "missing 'type' field");
  if (!dimension) throw InputError(path, "missing 'dimension' field");
  if (!sizes) throw InputError(path, "missing 'sizes' field");
  if (!encoding) throw InputError(path, "missing 'encoding' field");
  if (!bigEndian && scalarTypeSize(*type) > 1) {
    throw InputError(path, std::string("missing 'endian' field (required for ") + scalarTypeName(*type) + ")");
  }
  info.type = *type;
  info.encoding = *encoding;
  info.bigEndian = bigEndian.value_or(false);

  double size = 1.0;
  if (!directions.empty()) {
    if (directions.size() != 3) {
      throw InputError(path, "expected 3 space directions, found " + std::to_string(directions.size()), directionsLine);
    }
    Eigen::Vector3d diag;
    for (int a = 0; a < 3; ++a) {
      const auto& d = directions[static_cast<std::size_t>(a)];
      if (!d) throw InputError(path, std::string("space direction 'none' on a spatial axis; ") + kAxisAligned, directionsLine);
      const double len = d->norm();
      for (int b = 0; b < 3; ++b) {
        if (b != a && std::abs((*d)[b]) > 1e-9 * len) {
          throw InputError(path, std::string("space directions are rotated; ") + kAxisAligned, directionsLine);
        }
      }
      if (!((*d)[a] > 0.0)) {
        throw InputError(path, std::string("space directions point along a negative axis; ") + kAxisAligned,
                         directionsLine);
      }
      diag[a] = (*d)[a];
    }
    if (std::abs(diag.y() - diag.x()) > 1e-6 * diag.x() || std::abs(diag.z() - diag.x()) > 1e-6 * diag.x()) {
      throw InputError(path,
                       "voxels are not cubic (" + formatDouble(diag.x()) + " x " + formatDouble(diag.y()) + " x " +
                           formatDouble(diag.z()) + " m); " + kAxisAligned,
                       directionsLine);
    }
    size = diag.x();
  } else if (spacings) {
    const Eigen::Vector3d& s = *spacings;
    if (!(s.x() > 0.0) || std::abs(s.y() - s.x()) > 1e-6 * s.x() || std::abs(s.z() - s.x()) > 1e-6 * s.x()) {
      throw InputError(path, "spacings are not equal and positive; voxnav needs cubic voxels", spacingsLine);
    }
    size = s.x();
  }
  const Eigen::Vector3d centre0 = spaceOrigin.value_or(Eigen::Vector3d::Zero());
  Eigen::Vector3d corner = centre0 - Eigen::Vector3d::Constant(0.5 * size);
  // The exact corner voxnav wrote, unless another tool has since moved the volume.
  const auto exact = info.keyValues.find(kGridOriginKey);
  if (exact != info.keyValues.end()) {
    const auto c = parseVector(exact->second);
    if (c && ((*c - corner).cwiseAbs().array() <= 1e-6 * size).all()) corner = *c;
    info.keyValues.erase(exact);
  }
  info.geometry = GridGeometry(*sizes, corner, size);
  if (!info.geometry.valid()) throw InputError(path, "invalid grid geometry " + info.geometry.describe());
  // Both corners of the volume within the bound every reader applies to points (coordinates.h):
  // `space directions (1e308,0,0)` is no voxel, and a volume reaching 1e6 m is no building.
  const Eigen::Vector3d far = corner + info.geometry.dims.cast<double>() * size;
  const std::string cornerProblem = detail::coordinateProblem(corner), farProblem = detail::coordinateProblem(far);
  if (!cornerProblem.empty() || !farProblem.empty()) {
    throw InputError(path, "implausible grid geometry (" + info.geometry.describe() + "): the corner " +
                               (cornerProblem.empty() ? farProblem : cornerProblem),
                     directionsLine);
  }
  return h;
}

FilePtr openForReading(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not a NRRD file");
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  return f;
}

// ---------------------------------------------------------------- data

void readRaw(std::FILE* f, const std::string& path, const NrrdInfo& info, unsigned char* out, std::size_t bytes) {
  std::error_code ec;
  const auto fileSize = std::filesystem::file_size(path, ec);
  if (!ec) {
    const std::size_t available = fileSize > info.dataOffset ? static_cast<std::size_t>(fileSize) - info.dataOffset : 0;
    if (available < bytes) {
      throw InputError(path, "truncated data: expected " + std::to_string(bytes) + " bytes, found " +
                                 std::to_string(available));
    }
    if (available > bytes) {
      throw InputError(path, std::to_string(available - bytes) + " bytes after the expected " + std::to_string(bytes) +
                                 " bytes of raw data (do the sizes and type match the data?)");
    }
  }
  const std::size_t got = std::fread(out, 1, bytes, f);
  if (got != bytes) {
    if (std::ferror(f)) throw InputError(path, std::string("read error: ") + std::strerror(errno));
    throw InputError(path, "truncated data: expected " + std::to_string(bytes) + " bytes, found " + std::to_string(got));
  }
}

void readGzip(std::FILE* f, const std::string& path, unsigned char* out, std::size_t bytes) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw std::bad_alloc();  // 15+32: gzip or zlib header
  struct Guard {
    z_stream* z;
    ~Guard() { inflateEnd(z); }
  } guard{&zs};

  std::vector<unsigned char> in(kChunk);
  std::array<unsigned char, 64> scratch{};
  std::size_t produced = 0;
  bool ended = false;
  while (!ended) {
    if (zs.avail_in == 0) {
      const std::size_t n = std::fread(in.data(), 1, in.size(), f);
      if (n == 0) {
        if (std::ferror(f)) throw InputError(path, std::string("read error: ") + std::strerror(errno));
        break;  // end of file before the end of the gzip stream
      }
      zs.next_in = in.data();
      zs.avail_in = static_cast<uInt>(n);
    }
    const std::size_t room = bytes - produced;
    if (room == 0) {  // all data is there: the stream must end without producing more
      zs.next_out = scratch.data();
      zs.avail_out = static_cast<uInt>(scratch.size());
    } else {
      zs.next_out = out + produced;
      zs.avail_out = static_cast<uInt>(std::min<std::size_t>(room, std::size_t{1} << 30));
    }
    const uInt before = zs.avail_out;
    const int ret = inflate(&zs, Z_NO_FLUSH);
    const std::size_t got = before - zs.avail_out;
    if (room == 0 && got > 0) {
      throw InputError(path, "the gzip data holds more than the expected " + std::to_string(bytes) +
                                 " bytes (do the sizes and type match the data?)");
    }
    if (room > 0) produced += got;
    if (ret == Z_STREAM_END) {
      ended = true;
    } else if (ret == Z_DATA_ERROR || ret == Z_NEED_DICT || ret == Z_STREAM_ERROR) {
      throw InputError(path, std::string("corrupt gzip data (zlib: ") + (zs.msg ? zs.msg : "invalid data") + ")");
    } else if (ret == Z_MEM_ERROR) {
      throw std::bad_alloc();
    } else if (ret == Z_BUF_ERROR && zs.avail_in > 0 && zs.avail_out > 0) {
      throw InputError(path, "corrupt gzip data (zlib makes no progress)");
    }
  }
  if (!ended) {
    if (produced < bytes) {
      throw InputError(path, "truncated gzip data: expected " + std::to_string(bytes) + " bytes, decompressed " +
                                 std::to_string(produced) + " before the file ended");
    }
    throw InputError(path, "truncated gzip data: the file ends before the end of the gzip stream (all " +
                               std::to_string(bytes) + " bytes decompressed, but the checksum is missing)");
  }
  if (produced < bytes) {
    throw InputError(path, "truncated data: the gzip stream holds " + std::to_string(produced) + " bytes, expected " +
                               std::to_string(bytes));
  }
}

void swapBytes(unsigned char* data, std::size_t count, std::size_t width) {
  if (width < 2) return;
  for (std::size_t i = 0; i < count; ++i) std::reverse(data + i * width, data + (i + 1) * width);
}

std::string makeHeader(const GridGeometry& g, ScalarType type, NrrdEncoding encoding,
                       const std::map<std::string, std::string>& keyValues) {
  const double s = g.voxelSize;
  const double h = 0.5 * s;
  std::string hdr = "NRRD0004\n";
  hdr += "# voxnav grid: " + g.describe() + "; space origin is the centre of voxel (0,0,0)\n";
  hdr += std::string("type: ") + scalarTypeName(type) + "\n";
  hdr += "dimension: 3\n";
  hdr += "space: right-anterior-superior\n";
  hdr += "sizes: " + std::to_string(g.dims.x()) + " " + std::to_string(g.dims.y()) + " " + std::to_string(g.dims.z()) + "\n";
  hdr += "space directions: " + formatVector(s, 0, 0) + " " + formatVector(0, s, 0) + " " + formatVector(0, 0, s) + "\n";
  hdr += "kinds: domain domain domain\n";
  hdr += "endian: little\n";
  hdr += std::string("encoding: ") + nrrdEncodingName(encoding) + "\n";
  hdr += "space origin: " + formatVector(g.origin.x() + h, g.origin.y() + h, g.origin.z() + h) + "\n";
  // (centre - h) may differ from the corner by an ulp: the exact corner goes along as a key.
  hdr += std::string(kGridOriginKey) + ":=" + formatVector(g.origin.x(), g.origin.y(), g.origin.z()) + "\n";
  for (const auto& [key, value] : keyValues) {
    if (key == kGridOriginKey) continue;  // ours, written above
    if (key.empty() || key.find(":=") != std::string::npos || key.find('\n') != std::string::npos ||
        key.find('\r') != std::string::npos || key[0] == '#') {
      throw std::invalid_argument("writeNrrd: invalid key '" + key +
                                  "' (keys must be non-empty, not start with '#', and hold no ':=' or newline)");
    }
    hdr += key + ":=" + escapeValue(value) + "\n";
  }
  hdr += "\n";
  return hdr;
}

[[noreturn]] void writeFailed(const std::string& path) {
  throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

void writeAll(std::FILE* f, const void* data, std::size_t bytes, const std::string& path) {
  if (bytes > 0 && std::fwrite(data, 1, bytes, f) != bytes) writeFailed(path);
}

void writeGzip(std::FILE* f, const unsigned char* data, std::size_t bytes, const std::string& path) {
  z_stream zs{};
  if (deflateInit2(&zs, kGzipLevel, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::bad_alloc();
  struct Guard {
    z_stream* z;
    ~Guard() { deflateEnd(z); }
  } guard{&zs};
  std::vector<unsigned char> out(kChunk);
  std::size_t consumed = 0;
  int ret = Z_OK;
  do {
    if (zs.avail_in == 0 && consumed < bytes) {
      const std::size_t n = std::min<std::size_t>(bytes - consumed, std::size_t{1} << 30);
      zs.next_in = const_cast<unsigned char*>(data + consumed);  // zlib's API is not const-correct
      zs.avail_in = static_cast<uInt>(n);
      consumed += n;
    }
    const int flush = consumed == bytes ? Z_FINISH : Z_NO_FLUSH;
    zs.next_out = out.data();
    zs.avail_out = static_cast<uInt>(out.size());
    ret = deflate(&zs, flush);
    if (ret == Z_STREAM_ERROR) throw std::runtime_error("cannot write " + path + ": zlib deflate failed");
    writeAll(f, out.data(), out.size() - zs.avail_out, path);
  } while (ret != Z_STREAM_END);
}

void writeNrrdData(const std::string& path, const GridGeometry& g, ScalarType type, const void* data,
                   const std::map<std::string, std::string>& keyValues, NrrdEncoding encoding) {
  g.validate("writeNrrd");
  if (g.empty()) {
    throw std::invalid_argument("writeNrrd: cannot write an empty grid to " + path + " (NRRD sizes must be >= 1)");
  }
  const std::string header = makeHeader(g, type, encoding, keyValues);
  const std::size_t bytes = g.voxelCount() * scalarTypeSize(type);

  AtomicFile file(path);
  {
    FilePtr f(std::fopen(file.tempPath().c_str(), "wb"));
    if (!f) writeFailed(path);
    writeAll(f.get(), header.data(), header.size(), path);
    if (encoding == NrrdEncoding::Raw) {
      writeAll(f.get(), data, bytes, path);
    } else {
      writeGzip(f.get(), static_cast<const unsigned char*>(data), bytes, path);
    }
    if (std::fflush(f.get()) != 0 || std::ferror(f.get())) writeFailed(path);
    if (std::fclose(f.release()) != 0) writeFailed(path);
  }
  file.commit();
}

}  // namespace

NrrdInfo readNrrdInfo(const std::string& path) {
  FilePtr f = openForReading(path);
  return parseHeader(f.get(), path).info;
}

template <typename T>
void writeNrrd(const std::string& path, const DenseGrid<T>& grid, const std::map<std::string, std::string>& keyValues,
               NrrdEncoding encoding) {
  writeNrrdData(path, grid.geometry(), scalarTypeOf<T>(), grid.data(), keyValues, encoding);
}

template <typename T>
DenseGrid<T> readNrrd(const std::string& path, std::map<std::string, std::string>* keyValues) {
  FilePtr f = openForReading(path);
  ParsedHeader h = parseHeader(f.get(), path);
  const NrrdInfo& info = h.info;
  if (info.type != scalarTypeOf<T>()) {
    throw InputError(path,
                     std::string("the file holds ") + scalarTypeName(info.type) + " voxels, but " +
                         scalarTypeName(scalarTypeOf<T>()) + " voxels were expected",
                     h.typeLine);
  }
  DenseGrid<T> grid(info.geometry);  // applies the memory budget before any data is read
  const std::size_t bytes = grid.size() * sizeof(T);
  auto* out = reinterpret_cast<unsigned char*>(grid.data());
  if (std::fseek(f.get(), static_cast<long>(info.dataOffset), SEEK_SET) != 0) {
    throw InputError(path, std::string("cannot read: ") + std::strerror(errno));
  }
  if (info.encoding == NrrdEncoding::Raw) readRaw(f.get(), path, info, out, bytes);
  else readGzip(f.get(), path, out, bytes);
  if (info.bigEndian) swapBytes(out, grid.size(), sizeof(T));
  if (keyValues) *keyValues = info.keyValues;
  return grid;
}

template void writeNrrd<std::uint8_t>(const std::string&, const DenseGrid<std::uint8_t>&,
                                      const std::map<std::string, std::string>&, NrrdEncoding);
template void writeNrrd<std::uint16_t>(const std::string&, const DenseGrid<std::uint16_t>&,
                                       const std::map<std::string, std::string>&, NrrdEncoding);
template void writeNrrd<std::uint32_t>(const std::string&, const DenseGrid<std::uint32_t>&,
                                       const std::map<std::string, std::string>&, NrrdEncoding);
template void writeNrrd<float>(const std::string&, const DenseGrid<float>&, const std::map<std::string, std::string>&,
                               NrrdEncoding);
template DenseGrid<std::uint8_t> readNrrd<std::uint8_t>(const std::string&, std::map<std::string, std::string>*);
template DenseGrid<std::uint16_t> readNrrd<std::uint16_t>(const std::string&, std::map<std::string, std::string>*);
template DenseGrid<std::uint32_t> readNrrd<std::uint32_t>(const std::string&, std::map<std::string, std::string>*);
template DenseGrid<float> readNrrd<float>(const std::string&, std::map<std::string, std::string>*);

// ---------------------------------------------------------------- models

ModelFile readModel(const std::string& path) {
  ModelFile m;
  m.grid = readNrrd<std::uint8_t>(path, &m.keyValues);
  const auto it = m.keyValues.find(kClassesKey);
  if (it != m.keyValues.end()) {
    try {
      m.scheme = parseClassScheme(it->second);
    } catch (const std::invalid_argument&) {
      throw InputError(path, std::string("unknown ") + kClassesKey + " '" + it->second +
                                 "' (expected 'air/hard' or '" + classSchemeName(ClassScheme::Carved) + "')");
    }
    m.keyValues.erase(it);
  }
  const std::uint8_t maxValue = largestClass(m.scheme);
  const auto& v = m.grid.values();
  const auto bad = std::find_if(v.begin(), v.end(), [&](std::uint8_t x) { return x > maxValue; });
  if (bad != v.end()) {
    const Eigen::Vector3i at = m.grid.geometry().coords(static_cast<std::size_t>(bad - v.begin()));
    throw InputError(path, "voxel (" + std::to_string(at.x()) + "," + std::to_string(at.y()) + "," +
                               std::to_string(at.z()) + ") holds " + std::to_string(*bad) + ", which is not a class of " +
                               classSchemeName(m.scheme) + " (0.." + std::to_string(maxValue) + ")");
  }
  return m;
}

void writeModel(const std::string& path, const VoxelModel& grid, ClassScheme scheme,
                std::map<std::string, std::string> extra) {
  const std::uint8_t maxValue = largestClass(scheme);
  const auto& v = grid.values();
  const auto bad = std::find_if(v.begin(), v.end(), [&](std::uint8_t x) { return x > maxValue; });
  if (bad != v.end()) {
    throw std::invalid_argument("writeModel: value " + std::to_string(*bad) + " is not a class of " +
                                classSchemeName(scheme));
  }
  extra[kClassesKey] = classSchemeName(scheme);
  writeNrrd(path, grid, extra, NrrdEncoding::Gzip);
}

}  // namespace voxnav::io
