// Our own ASTM E57 reader: file header, checked pages, XML, CompressedVector binary sections.
//
// What: every `/data3D` scan of an E57 file as a ScanCloud (e57.h says which fields count and how
// invalid states become misses).
//
// How: the file is a sequence of 1024-byte pages, each 1020 bytes of data and a CRC-32C; the data
// bytes of all pages form the "logical" file. PagedFile maps the file (file_bytes.h), copies
// logical byte ranges out page by page and checks each page's checksum the first time it is
// touched. The header gives the XML section (physical offset, logical
// length); the XML becomes a DOM (e57_xml.cpp). For each data3D child, the prototype's terminal
// fields, depth-first, are the bytestreams. The binary section is walked packet by packet from
// its first data packet to its end; each data packet's bytestream buffers are appended to their
// field's bit stream, which decodes as many whole values as it holds (and no more than
// recordCount, so the padding bits of the last word are never taken for values). Records are
// assembled as soon as every field has a value for them, so memory stays at about one packet per
// field besides the output. Values: Integer = minimum + bits, ScaledInteger = (minimum + bits) *
// scale + offset, Float = IEEE single/double; all as double.
//
// Cost: O(file size) time, every page checksummed once (CRC-32C by SSE 4.2's crc32 instruction
// where the CPU has it, else a 256-entry table); memory O(output + one packet).
//
// References: ASTM E2807-11, "Standard Specification for 3D Imaging Data Exchange, Version 1.0";
// libE57Format (A. Maloney, K. Ackley): CheckedFile.cpp (pages, CRC byte order), Packet.cpp and
// SectionHeaders.h (packet and section layout), Decoder.cpp (bit packing), ImageFileImpl.cpp
// (bitsNeeded). No code is taken from it.

#include <voxnav/io/e57.h>

#if defined(__x86_64__)
#include <nmmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>

#include <Eigen/Geometry>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>

#include "coordinates.h"
#include "e57_format.h"
#include "file_bytes.h"

namespace voxnav::io {

using namespace e57detail;

namespace {

std::array<std::uint32_t, 256> makeCrcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    t[i] = c;
  }
  return t;
}

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

/// The logical view of an E57 file, with every page's checksum verified on first use.
class PagedFile {
 public:
  explicit PagedFile(const std::string& path) : path_(path), map_(path) {
    physicalLength_ = map_.size();
    if (physicalLength_ < kPhysicalPage) {
      throw InputError(path, "not an E57 file: " + std::to_string(physicalLength_) +
                                 " bytes is less than one 1024-byte page (truncated?)");
    }
    if (physicalLength_ % kPhysicalPage != 0) {
      throw InputError(path, "truncated E57 file: " + std::to_string(physicalLength_) +
                                 " bytes is not a whole number of 1024-byte pages");
    }
    pages_ = physicalLength_ / kPhysicalPage;
    verified_.assign(static_cast<std::size_t>(pages_), false);
  }

  [[nodiscard]] std::uint64_t physicalLength() const { return physicalLength_; }
  [[nodiscard]] std::uint64_t logicalLength() const { return pages_ * kLogicalPage; }
  [[nodiscard]] const std::string& path() const { return path_; }

  /// Copies logical bytes [offset, offset + n) into `out`; `what` names them in errors.
  void read(std::uint64_t offset, std::size_t n, std::uint8_t* out, const std::string& what) {
    if (offset > logicalLength() || n > logicalLength() - offset) {
      throw InputError(path_, what + " lies beyond the end of the file (logical offset " + std::to_string(offset) +
                                  ", " + std::to_string(n) + " bytes; the file holds " +
                                  std::to_string(logicalLength()) + "): truncated file?");
    }
    while (n > 0) {
      const std::uint64_t page = offset / kLogicalPage;
      const std::size_t within = static_cast<std::size_t>(offset % kLogicalPage);
      const std::size_t take = std::min<std::size_t>(n, static_cast<std::size_t>(kLogicalPage) - within);
      load(page);
      std::memcpy(out, page_ + within, take);
      out += take;
      n -= take;
      offset += take;
    }
  }

 private:
  void load(std::uint64_t page) {
    if (page == current_) return;
    page_ = reinterpret_cast<const std::uint8_t*>(map_.data()) + page * kPhysicalPage;
    if (!verified_[static_cast<std::size_t>(page)]) {
      const std::uint32_t computed = crc32c(page_, static_cast<std::size_t>(kLogicalPage));
      const std::uint8_t* s = page_ + kLogicalPage;
      const std::uint32_t stored =
          (std::uint32_t{s[0]} << 24) | (std::uint32_t{s[1]} << 16) | (std::uint32_t{s[2]} << 8) | std::uint32_t{s[3]};
      if (stored != computed) {
        throw InputError(path_, "bad checksum on page " + std::to_string(page) + " (physical offset " +
                                    std::to_string(page * kPhysicalPage) + "): stored " + hex32(stored) +
                                    ", computed " + hex32(computed) + "; the file is damaged");
      }
      verified_[static_cast<std::size_t>(page)] = true;
    }
    current_ = page;
  }

  std::string path_;
  detail::MappedFile map_;
  std::uint64_t physicalLength_ = 0, pages_ = 0;
  std::uint64_t current_ = std::numeric_limits<std::uint64_t>::max();
  const std::uint8_t* page_ = nullptr;  ///< page current_ in the mapping
  std::vector<bool> verified_;
};

// ---------------------------------------------------------------------------------------------
// XML values

class Xml {
 public:
  Xml(const std::string& path) : path_(path) {}

  [[noreturn]] void fail(const XmlElement& e, const std::string& message) const {
    throw InputError(path_, "XML line " + std::to_string(e.line) + ": " + message);
  }
  [[nodiscard]] std::string type(const XmlElement& e) const {
    const std::string* t = e.attribute("type");
    if (t == nullptr) fail(e, "element <" + e.name + "> has no type attribute");
    return *t;
  }
  void expectType(const XmlElement& e, const char* wanted) const {
    const std::string t = type(e);
    if (t != wanted) fail(e, "<" + e.name + "> is a " + t + ", expected a " + wanted);
  }

  static std::string trim(const std::string& s) {
    const auto a = s.find_first_not_of(" \t\r\n");
    if (a == std::string::npos) return {};
    const auto b = s.find_last_not_of(" \t\r\n");
    return s.substr(a, b - a + 1);
  }

  [[nodiscard]] double toDouble(const XmlElement& e, const std::string& text, const std::string& what) const {
    const std::string t = trim(text);
    if (t.empty()) return 0.0;
    double v = 0.0;
    const char* b = t.data();
    if (*b == '+') ++b;
    const auto [ptr, ec] = std::from_chars(b, t.data() + t.size(), v);
    if (ec != std::errc() || ptr != t.data() + t.size() || !std::isfinite(v)) {
      fail(e, what + " is not a number: '" + t.substr(0, 40) + "'");
    }
    return v;
  }
  [[nodiscard]] std::int64_t toInt(const XmlElement& e, const std::string& text, const std::string& what) const {
    const std::string t = trim(text);
    if (t.empty()) return 0;
    std::int64_t v = 0;
    const char* b = t.data();
    if (*b == '+') ++b;
    const auto [ptr, ec] = std::from_chars(b, t.data() + t.size(), v);
    if (ec != std::errc() || ptr != t.data() + t.size())
      fail(e, what + " is not an integer: '" + t.substr(0, 40) + "'");
    return v;
  }
  [[nodiscard]] std::uint64_t toUInt(const XmlElement& e, const std::string& text, const std::string& what) const {
    const std::string t = trim(text);
    std::uint64_t v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || ptr != t.data() + t.size()) {
      fail(e, what + " is not a non-negative integer: '" + t.substr(0, 40) + "'");
    }
    return v;
  }

  /// The value of a Float (or Integer / ScaledInteger) child; `fallback` when absent.
  [[nodiscard]] double number(const XmlElement& parent, const char* childName, double fallback) const {
    const XmlElement* c = parent.child(childName);
    if (c == nullptr) return fallback;
    const std::string t = type(*c);
    if (t == "Float") return toDouble(*c, c->text, std::string("<") + childName + ">");
    if (t == "Integer") return static_cast<double>(toInt(*c, c->text, std::string("<") + childName + ">"));
    if (t == "ScaledInteger") {
      const double raw = static_cast<double>(toInt(*c, c->text, std::string("<") + childName + ">"));
      const double scale = c->attribute("scale") ? toDouble(*c, *c->attribute("scale"), "scale") : 1.0;
      const double offset = c->attribute("offset") ? toDouble(*c, *c->attribute("offset"), "offset") : 0.0;
      return raw * scale + offset;
    }
    fail(*c, std::string("<") + childName + "> is a " + t + ", expected a number");
  }
  [[nodiscard]] std::string string(const XmlElement& parent, const char* childName) const {
    const XmlElement* c = parent.child(childName);
    if (c == nullptr) return {};
    expectType(*c, "String");
    return c->text;
  }

 private:
  std::string path_;
};

// ---------------------------------------------------------------------------------------------
// Prototype fields and their bit streams

enum class FieldType { Integer, ScaledInteger, Float, String };

struct Field {
  std::string name;
  FieldType type = FieldType::Float;
  int bits = 0;  // per value; 0 for a constant integer; 32 / 64 for floats; unused for strings
  std::int64_t minimum = 0;
  double scale = 1.0, offset = 0.0;

  // Decoding state.
  std::vector<std::uint8_t> bytes;  // not yet consumed bytes of the stream
  std::uint64_t bitPos = 0;         // first unread bit in `bytes`
  std::uint64_t decoded = 0;        // values decoded so far
  std::vector<double> values;       // decoded, not yet assembled into records
  std::size_t head = 0;
};

void collectFields(const Xml& xml, const XmlElement& node, const std::string& prefix, std::vector<Field>& out) {
  for (const XmlElement& c : node.children) {
    const std::string name = prefix.empty() ? c.name : prefix + "/" + c.name;
    const std::string type = xml.type(c);
    Field f;
    f.name = name;
    if (type == "Structure") {
      collectFields(xml, c, name, out);
      continue;
    }
    if (type == "Integer" || type == "ScaledInteger") {
      f.type = type == "Integer" ? FieldType::Integer : FieldType::ScaledInteger;
      const std::string* lo = c.attribute("minimum");
      const std::string* hi = c.attribute("maximum");
      const std::int64_t minimum = lo ? xml.toInt(c, *lo, "minimum") : std::numeric_limits<std::int64_t>::min();
      const std::int64_t maximum = hi ? xml.toInt(c, *hi, "maximum") : std::numeric_limits<std::int64_t>::max();
      if (minimum > maximum) xml.fail(c, "prototype field '" + name + "' has minimum > maximum");
      f.minimum = minimum;
      f.bits = bitsNeeded(minimum, maximum);
      if (f.type == FieldType::ScaledInteger) {
        f.scale = c.attribute("scale") ? xml.toDouble(c, *c.attribute("scale"), "scale") : 1.0;
        f.offset = c.attribute("offset") ? xml.toDouble(c, *c.attribute("offset"), "offset") : 0.0;
        if (f.scale == 0.0) xml.fail(c, "prototype field '" + name + "' has scale 0");
      }
    } else if (type == "Float") {
      f.type = FieldType::Float;
      const std::string* precision = c.attribute("precision");
      if (precision == nullptr || *precision == "double")
        f.bits = 64;
      else if (*precision == "single")
        f.bits = 32;
      else
        xml.fail(c, "prototype field '" + name + "' has precision '" + *precision + "' (single or double)");
    } else if (type == "String") {
      f.type = FieldType::String;
    } else {
      xml.fail(c, "unknown prototype field type '" + type + "' of '" + name +
                      "' (expected Integer, ScaledInteger, Float, String or Structure)");
    }
    out.push_back(std::move(f));
  }
}

std::uint64_t readBits(const std::vector<std::uint8_t>& b, std::uint64_t pos, int bits) {
  if ((pos & 7u) == 0 && (bits & 7) == 0) {
    std::uint64_t v = 0;
    std::memcpy(&v, b.data() + (pos >> 3), static_cast<std::size_t>(bits >> 3));
    return v;
  }
  if (bits <= 56 && (pos >> 3) + 8 <= b.size()) {  // one unaligned 8-byte load holds the value
    std::uint64_t w;
    std::memcpy(&w, b.data() + (pos >> 3), 8);
    return (w >> (pos & 7u)) & ((std::uint64_t{1} << bits) - 1u);
  }
  std::uint64_t v = 0;
  int got = 0;
  while (got < bits) {
    const std::uint64_t byte = pos >> 3;
    const int off = static_cast<int>(pos & 7u);
    const int take = std::min(8 - off, bits - got);
    const std::uint64_t chunk = (static_cast<std::uint64_t>(b[byte]) >> off) & ((1u << take) - 1u);
    v |= chunk << got;
    got += take;
    pos += static_cast<std::uint64_t>(take);
  }
  return v;
}

/// An Integer or ScaledInteger with minimum = maximum: no bits, every record has that value.
bool constant(const Field& f) { return f.type != FieldType::String && f.type != FieldType::Float && f.bits == 0; }

double constantValue(const Field& f) {
  const auto v = static_cast<double>(f.minimum);
  return f.type == FieldType::ScaledInteger ? v * f.scale + f.offset : v;
}

/// Decodes the whole values `f.bytes` holds, up to `records` in total.
void decodeAvailable(Field& f, std::uint64_t records) {
  if (constant(f)) return;  // no bits (the stream should be empty; whatever it holds is ignored)
  const std::uint64_t available = static_cast<std::uint64_t>(f.bytes.size()) * 8u;
  if (f.type == FieldType::String) {
    // Byte-aligned: a 1-byte prefix (LSB 0, length = byte >> 1) or an 8-byte one (LSB 1).
    while (f.decoded < records) {
      const std::uint64_t at = f.bitPos >> 3;
      if (at >= f.bytes.size()) break;
      const bool longPrefix = (f.bytes[at] & 1u) != 0;
      const std::uint64_t prefix = longPrefix ? 8 : 1;
      if (at + prefix > f.bytes.size()) break;
      std::uint64_t length = 0;
      if (longPrefix) {
        for (int i = 7; i >= 0; --i) length = (length << 8) | f.bytes[at + static_cast<std::uint64_t>(i)];
        length >>= 1;
      } else {
        length = f.bytes[at] >> 1;
      }
      if (length > f.bytes.size() || at + prefix + length > f.bytes.size()) break;
      f.bitPos = (at + prefix + length) * 8;
      f.values.push_back(0.0);
      ++f.decoded;
    }
    return;
  }
  // As many whole values as the bytes hold (at most the records still to come), decoded into place.
  const auto bits = static_cast<std::uint64_t>(f.bits);
  if (f.decoded >= records || f.bitPos + bits > available) return;
  const std::uint64_t n = std::min(records - f.decoded, (available - f.bitPos) / bits);
  const std::size_t base = f.values.size();
  f.values.resize(base + static_cast<std::size_t>(n));
  double* out = f.values.data() + base;
  if (f.type == FieldType::Float) {
    // IEEE values are whole bytes (32 or 64 bits), so the stream stays byte-aligned.
    const std::uint8_t* src = f.bytes.data() + (f.bitPos >> 3);
    if (f.bits == 32) {
      for (std::uint64_t i = 0; i < n; ++i) {
        float x;
        std::memcpy(&x, src + 4 * i, sizeof x);
        out[i] = x;
      }
    } else {
      std::memcpy(out, src, static_cast<std::size_t>(n) * sizeof(double));
    }
  } else {
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::uint64_t raw = readBits(f.bytes, f.bitPos + i * bits, f.bits);
      const std::int64_t v = static_cast<std::int64_t>(static_cast<std::uint64_t>(f.minimum) + raw);
      out[i] = f.type == FieldType::ScaledInteger ? static_cast<double>(v) * f.scale + f.offset : static_cast<double>(v);
    }
  }
  f.bitPos += n * bits;
  f.decoded += n;
}

/// Drops the consumed bytes and values of a field.
void compact(Field& f) {
  const std::uint64_t whole = f.bitPos >> 3;
  if (whole > 0) {
    f.bytes.erase(f.bytes.begin(), f.bytes.begin() + static_cast<std::ptrdiff_t>(whole));
    f.bitPos -= whole * 8;
  }
  if (f.head > 0) {
    f.values.erase(f.values.begin(), f.values.begin() + static_cast<std::ptrdiff_t>(f.head));
    f.head = 0;
  }
}

struct Roles {
  int cx = -1, cy = -1, cz = -1, cState = -1;
  int sr = -1, sa = -1, se = -1, sState = -1;
  [[nodiscard]] bool cartesian() const { return cx >= 0 && cy >= 0 && cz >= 0; }
  [[nodiscard]] bool spherical() const { return sr >= 0 && sa >= 0 && se >= 0; }
};

class ScanDecoder {
 public:
  ScanDecoder(PagedFile& file, std::vector<Field>& fields, const Roles& roles, std::uint64_t records, const Pose& pose,
              ScanCloud& out, E57ScanInfo& info)
      : file_(file), fields_(fields), roles_(roles), records_(records), out_(out), info_(info) {
    R_ = pose.orientation.normalized().toRotationMatrix();
    t_ = pose.position;
    value_.resize(fields_.size());
    column_.resize(fields_.size(), Column{&kNoValue, 0});
  }

  void run(std::uint64_t sectionPhysical, const std::string& scanLabel) {
    const std::string& path = file_.path();
    std::uint64_t sectionLogical = 0;
    if (!physicalToLogical(sectionPhysical, sectionLogical) || sectionPhysical >= file_.physicalLength()) {
      throw InputError(path, scanLabel + ": points fileOffset " + std::to_string(sectionPhysical) +
                                 " does not point at data in the file");
    }
    std::uint8_t header[kSectionHeaderSize];
    file_.read(sectionLogical, kSectionHeaderSize, header, scanLabel + ": the binary section header");
    if (header[0] != kCompressedVectorSection) {
      throw InputError(path, scanLabel + ": the section at physical offset " + std::to_string(sectionPhysical) +
                                 " is not a CompressedVector section (id " + std::to_string(header[0]) + ")");
    }
    const auto sectionLength = getLE<std::uint64_t>(header + 8);
    const auto dataPhysical = getLE<std::uint64_t>(header + 16);
    if (sectionLength < kSectionHeaderSize || sectionLength > file_.logicalLength() - sectionLogical) {
      throw InputError(path, scanLabel + ": the binary section's length " + std::to_string(sectionLength) +
                                 " runs past the end of the file (truncated?)");
    }
    const std::uint64_t sectionEnd = sectionLogical + sectionLength;
    reserve(sectionLength);
    if (records_ == 0) return;
    std::uint64_t pos = 0;
    if (!physicalToLogical(dataPhysical, pos) || pos < sectionLogical + kSectionHeaderSize || pos >= sectionEnd) {
      throw InputError(path, scanLabel + ": the first data packet (physical offset " + std::to_string(dataPhysical) +
                                 ") is not inside its section");
    }
    std::vector<std::uint8_t> packet;
    while (pos < sectionEnd && !done()) {
      std::uint8_t head[4];
      if (sectionEnd - pos < 4)
        throw InputError(path, scanLabel + ": a packet header runs past the end of its section");
      file_.read(pos, 4, head, scanLabel + ": a packet header");
      const std::size_t length = std::size_t{getLE<std::uint16_t>(head + 2)} + 1;
      const std::string where = scanLabel + ": packet at logical offset " + std::to_string(pos);
      if (length > sectionEnd - pos) throw InputError(path, where + " runs past the end of its section");
      if (head[0] == kDataPacket) {
        if (length < 6 || length % 4 != 0) {
          throw InputError(path, where + ": bad data packet length " + std::to_string(length));
        }
        packet.resize(length);
        file_.read(pos, length, packet.data(), where);
        feed(packet, where);
      } else if (head[0] != kIndexPacket && head[0] != kEmptyPacket) {
        throw InputError(path, where + ": unknown packet type " + std::to_string(head[0]));
      }
      pos += length;
    }
    if (!done()) {
      std::uint64_t least = records_;
      for (const Field& f : fields_) {
        if (!constant(f)) least = std::min(least, f.decoded);
      }
      throw InputError(path, scanLabel + ": the binary section holds " + std::to_string(least) + " of the " +
                                 std::to_string(records_) + " records its recordCount says (truncated or wrong count)");
    }
  }

 private:
  /// Room for the returns: recordCount, but never more records than the section's bytes can hold
  /// at the prototype's bits per record (a wrong or hostile count reserves no more than the file
  /// could fill).
  void reserve(std::uint64_t sectionLength) {
    std::uint64_t bitsPerRecord = 0;
    for (const Field& f : fields_) bitsPerRecord += f.type == FieldType::String ? 8u : static_cast<std::uint64_t>(f.bits);
    const std::uint64_t fits = sectionLength / std::max<std::uint64_t>(1, bitsPerRecord) * 8;
    const auto guess = static_cast<std::size_t>(std::min(records_, std::max<std::uint64_t>(fits, 1)));
    requireMemory(checkedBytes(guess, sizeof(Eigen::Vector3f), "E57 points"), "the points of " + file_.path());
    out_.points.reserve(guess);
    adviseHugePages(out_.points.data(), guess * sizeof(Eigen::Vector3f));
  }

  [[nodiscard]] bool done() const { return assembled_ >= records_; }

  void feed(const std::vector<std::uint8_t>& p, const std::string& where) {
    const std::size_t count = getLE<std::uint16_t>(p.data() + 4);
    if (count != fields_.size()) {
      throw InputError(file_.path(), where + ": " + std::to_string(count) + " bytestreams, but the prototype has " +
                                         std::to_string(fields_.size()) + " fields");
    }
    std::size_t at = 6 + 2 * count;
    if (at > p.size()) throw InputError(file_.path(), where + ": the bytestream lengths run past the packet");
    for (std::size_t j = 0; j < count; ++j) {
      const std::size_t n = getLE<std::uint16_t>(p.data() + 6 + 2 * j);
      if (n > p.size() - at)
        throw InputError(file_.path(), where + ": bytestream " + std::to_string(j) + " runs past the packet");
      Field& f = fields_[j];
      f.bytes.insert(f.bytes.end(), p.begin() + static_cast<std::ptrdiff_t>(at),
                     p.begin() + static_cast<std::ptrdiff_t>(at + n));
      at += n;
      decodeAvailable(f, records_);
    }
    assemble();
  }

  /// Turns every record that all fields have values for into a point, a miss, or nothing.
  void assemble() {
    std::uint64_t ready = records_ - assembled_;
    for (const Field& f : fields_) {
      if (constant(f)) continue;  // always there
      ready = std::min<std::uint64_t>(ready, f.values.size() - f.head);
    }
    // Per field the run of values these records take, or its constant (stride 0); the fields with
    // no role (intensity, row and column indices, ...) are only stepped over.
    for (std::size_t j = 0; j < fields_.size(); ++j) {
      Field& f = fields_[j];
      if (constant(f)) {
        value_[j] = constantValue(f);
        column_[j] = {&value_[j], 0};
      } else {
        column_[j] = {f.values.data() + f.head, 1};
        f.head += static_cast<std::size_t>(ready);
      }
    }
    const auto role = [this](int field) { return field >= 0 ? column_[static_cast<std::size_t>(field)] : Column{&kNoValue, 0}; };
    if (roles_.cartesian()) {
      const Column x = role(roles_.cx), y = role(roles_.cy), z = role(roles_.cz), state = role(roles_.cState);
      for (std::uint64_t k = 0; k < ready; ++k) record(Eigen::Vector3d(x.at(k), y.at(k), z.at(k)), state.at(k));
    } else {
      const Column r = role(roles_.sr), az = role(roles_.sa), el = role(roles_.se), state = role(roles_.sState);
      for (std::uint64_t k = 0; k < ready; ++k) {
        const double e = el.at(k), a = az.at(k), st = state.at(k);
        const Eigen::Vector3d d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
        record(st == 1.0 ? d : r.at(k) * d, st);
      }
    }
    assembled_ += ready;
    for (Field& f : fields_) compact(f);
  }

  /// One record: a point in the scanner frame (or, for a miss, its direction) and its invalid state.
  void record(const Eigen::Vector3d& p, double state) {
    if (state == 0.0 && p.allFinite()) {
      out_.points.push_back((R_ * p + t_).cast<float>());
      ++info_.returns;
    } else if (state == 1.0 && p.allFinite() && p.norm() > 0.0) {
      out_.misses.push_back((R_ * p.normalized()).cast<float>());
      ++info_.misses;
    } else {
      ++info_.invalid;
    }
  }

  PagedFile& file_;
  std::vector<Field>& fields_;
  Roles roles_;
  std::uint64_t records_;
  std::uint64_t assembled_ = 0;
  ScanCloud& out_;
  E57ScanInfo& info_;
  Eigen::Matrix3d R_;
  Eigen::Vector3d t_;
  /// Where assemble() takes a field's values: p[k * stride] for the k-th record.
  struct Column {
    const double* p;
    std::size_t stride;
    [[nodiscard]] double at(std::uint64_t k) const { return p[static_cast<std::size_t>(k) * stride]; }
  };
  static constexpr double kNoValue = 0.0;  // an absent invalid-state field: every record valid
  std::vector<double> value_;  // per field, its constant when it is one
  std::vector<Column> column_;
};

}  // namespace

#if defined(__x86_64__)
namespace {
// SSE 4.2's crc32 instruction computes CRC-32C (Castagnoli) itself, 8 bytes per instruction:
// compiled for that target in this function only and chosen at run time (no -march flags, which
// Debian's PCL and Eigen builds forbid: style.md).
__attribute__((target("sse4.2"))) std::uint32_t crc32cSse42(const std::uint8_t* data, std::size_t size) {
  std::uint64_t c = 0xFFFFFFFFu;
  for (; size >= 8; data += 8, size -= 8) {
    std::uint64_t v;
    std::memcpy(&v, data, 8);
    c = _mm_crc32_u64(c, v);
  }
  auto c32 = static_cast<std::uint32_t>(c);
  for (; size > 0; ++data, --size) c32 = _mm_crc32_u8(c32, *data);
  return c32 ^ 0xFFFFFFFFu;
}
}  // namespace
#endif

std::uint32_t crc32c(const std::uint8_t* data, std::size_t size) {
#if defined(__x86_64__)
  static const bool hardware = __builtin_cpu_supports("sse4.2");
  if (hardware) return crc32cSse42(data, size);
#endif
  static const std::array<std::uint32_t, 256> table = makeCrcTable();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void fixE57PageChecksums(std::vector<std::uint8_t>& bytes) {
  for (std::size_t p = 0; (p + 1) * kPhysicalPage <= bytes.size(); ++p) {
    std::uint8_t* page = bytes.data() + p * kPhysicalPage;
    const std::uint32_t c = crc32c(page, static_cast<std::size_t>(kLogicalPage));
    page[kLogicalPage + 0] = static_cast<std::uint8_t>(c >> 24);
    page[kLogicalPage + 1] = static_cast<std::uint8_t>(c >> 16);
    page[kLogicalPage + 2] = static_cast<std::uint8_t>(c >> 8);
    page[kLogicalPage + 3] = static_cast<std::uint8_t>(c);
  }
}

std::vector<ScanCloud> readE57(const std::string& path, std::vector<E57ScanInfo>* infoOut) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not an E57 file");
  PagedFile file(path);

  std::uint8_t h[kFileHeaderSize];
  file.read(0, kFileHeaderSize, h, "the file header");
  if (std::memcmp(h, "ASTM-E57", 8) != 0) throw InputError(path, "not an E57 file (no ASTM-E57 signature)");
  const auto major = getLE<std::uint32_t>(h + 8);
  const auto physicalLength = getLE<std::uint64_t>(h + 16);
  const auto xmlPhysical = getLE<std::uint64_t>(h + 24);
  const auto xmlLength = getLE<std::uint64_t>(h + 32);
  const auto pageSize = getLE<std::uint64_t>(h + 40);
  if (major != 1) throw InputError(path, "unsupported E57 major version " + std::to_string(major) + " (only 1)");
  if (pageSize != kPhysicalPage)
    throw InputError(path, "unsupported E57 page size " + std::to_string(pageSize) + " (only 1024)");
  if (physicalLength != file.physicalLength()) {
    throw InputError(path, "the header says the file is " + std::to_string(physicalLength) + " bytes, but it is " +
                               std::to_string(file.physicalLength()) +
                               (physicalLength > file.physicalLength() ? " (truncated)" : ""));
  }
  std::uint64_t xmlLogical = 0;
  if (!physicalToLogical(xmlPhysical, xmlLogical) || xmlLength == 0 || xmlLength > (1u << 30)) {
    throw InputError(path, "bad XML section in the header (physical offset " + std::to_string(xmlPhysical) + ", " +
                               std::to_string(xmlLength) + " bytes)");
  }
  // The section must lie in the file: a header claiming up to 1 GB of XML in a 4 KB file made
  // the reader allocate and clear it first (found by fuzz_e57: a 10 s timeout under ASan).
  const std::uint64_t logicalLength = file.physicalLength() / kPhysicalPage * kLogicalPage;
  if (xmlLogical > logicalLength || xmlLength > logicalLength - xmlLogical) {
    throw InputError(path, "the XML section (" + std::to_string(xmlLength) + " bytes at logical offset " +
                               std::to_string(xmlLogical) + ") reaches beyond the end of the file (" +
                               std::to_string(logicalLength) + " bytes of data)");
  }
  requireMemory(static_cast<std::size_t>(xmlLength), "the XML section of " + path);
  std::string text(static_cast<std::size_t>(xmlLength), '\0');
  file.read(xmlLogical, static_cast<std::size_t>(xmlLength), reinterpret_cast<std::uint8_t*>(text.data()),
            "the XML section");
  XmlElement root;
  try {
    root = parseXml(text);
  } catch (const XmlError& e) {
    throw InputError(path, "XML line " + std::to_string(e.line) + ": " + e.message);
  }
  const Xml xml(path);
  if (root.name != "e57Root") xml.fail(root, "the root element is <" + root.name + ">, not <e57Root>");
  xml.expectType(root, "Structure");

  std::vector<ScanCloud> scans;
  std::vector<E57ScanInfo> infos;
  const XmlElement* data3D = root.child("data3D");
  const std::string stem = std::filesystem::path(path).stem().string();
  if (data3D != nullptr) {
    xml.expectType(*data3D, "Vector");
    for (std::size_t i = 0; i < data3D->children.size(); ++i) {
      const XmlElement& scan = data3D->children[i];
      xml.expectType(scan, "Structure");
      const std::string label = "data3D[" + std::to_string(i) + "]";
      E57ScanInfo info;
      info.guid = xml.string(scan, "guid");
      info.name = xml.string(scan, "name");
      ScanCloud cloud;
      if (const XmlElement* pose = scan.child("pose")) {
        xml.expectType(*pose, "Structure");
        info.hasPose = true;
        if (const XmlElement* rot = pose->child("rotation")) {
          xml.expectType(*rot, "Structure");
          const Eigen::Quaterniond q(xml.number(*rot, "w", 1.0), xml.number(*rot, "x", 0.0), xml.number(*rot, "y", 0.0),
                                     xml.number(*rot, "z", 0.0));
          if (!(q.norm() > 0.5 && q.norm() < 1.5))
            xml.fail(*rot, label + ": the pose rotation is not a unit quaternion");
          cloud.pose.orientation = q.normalized();
        }
        if (const XmlElement* tr = pose->child("translation")) {
          xml.expectType(*tr, "Structure");
          cloud.pose.position =
              Eigen::Vector3d(xml.number(*tr, "x", 0.0), xml.number(*tr, "y", 0.0), xml.number(*tr, "z", 0.0));
          detail::requirePlausible(cloud.pose.position, path, label + ": the pose translation");
        }
      }
      const XmlElement* points = scan.child("points");
      if (points == nullptr) xml.fail(scan, label + " has no <points>");
      xml.expectType(*points, "CompressedVector");
      const std::string* fileOffset = points->attribute("fileOffset");
      const std::string* recordCount = points->attribute("recordCount");
      if (fileOffset == nullptr || recordCount == nullptr) {
        xml.fail(*points, label + ": <points> lacks the fileOffset or recordCount attribute");
      }
      const std::uint64_t offset = xml.toUInt(*points, *fileOffset, "fileOffset");
      info.records = xml.toUInt(*points, *recordCount, "recordCount");
      const XmlElement* prototype = points->child("prototype");
      if (prototype == nullptr) xml.fail(*points, label + ": <points> has no <prototype>");
      xml.expectType(*prototype, "Structure");
      std::vector<Field> fields;
      collectFields(xml, *prototype, "", fields);
      if (fields.empty()) xml.fail(*prototype, label + ": the prototype has no fields");
      if (const XmlElement* codecs = points->child("codecs")) {
        for (const XmlElement& codec : codecs->children) {
          if (codec.child("bitPackCodec") == nullptr)
            xml.fail(codec, label + ": unsupported codec (only bitPackCodec)");
        }
      }
      Roles roles;
      for (std::size_t j = 0; j < fields.size(); ++j) {
        const std::string& n = fields[j].name;
        const int k = static_cast<int>(j);
        int* slot = n == "cartesianX"              ? &roles.cx
                    : n == "cartesianY"            ? &roles.cy
                    : n == "cartesianZ"            ? &roles.cz
                    : n == "cartesianInvalidState" ? &roles.cState
                    : n == "sphericalRange"        ? &roles.sr
                    : n == "sphericalAzimuth"      ? &roles.sa
                    : n == "sphericalElevation"    ? &roles.se
                    : n == "sphericalInvalidState" ? &roles.sState
                                                   : nullptr;
        if (slot != nullptr) {
          if (fields[j].type == FieldType::String) xml.fail(*prototype, label + ": field '" + n + "' is a String");
          *slot = k;
        }
        info.fields.push_back(n);
      }
      if (!roles.cartesian() && !roles.spherical()) {
        xml.fail(*prototype, label + ": the prototype has neither cartesianX/Y/Z nor sphericalRange/Azimuth/Elevation");
      }
      ScanDecoder decoder(file, fields, roles, info.records, cloud.pose, cloud, info);
      decoder.run(offset, label + (info.name.empty() ? "" : " '" + info.name + "'"));
      detail::requirePlausiblePoints(cloud.points.data(), cloud.points.size(), path, false, label + ": point");
      scans.push_back(std::move(cloud));
      infos.push_back(std::move(info));
    }
  }
  for (std::size_t i = 0; i < scans.size(); ++i) {
    if (infos[i].name.empty()) infos[i].name = scans.size() == 1 ? stem : stem + "_" + std::to_string(i);
    scans[i].name = infos[i].name;
  }
  if (infoOut != nullptr) *infoOut = std::move(infos);
  return scans;
}

}  // namespace voxnav::io
