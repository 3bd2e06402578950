// A small ASTM E57 writer: scans with poses, returns and misses, in checked pages.
//
// What: one `/data3D` child per ScanCloud, its points in the scan's local frame as a
// CompressedVector of three coordinates (Float, ScaledInteger or spherical Float) and an invalid
// state (0 return, 1 direction only), the pose as a quaternion and a translation (e57.h).
//
// How: the logical file is a 48-byte header placeholder, then per scan a CompressedVector
// section (32-byte header, data packets) and finally the XML, which can only be written once
// every section's offset is known. Each field's values are bit-packed into one
// continuous little-endian stream (Float: 4 or 8 bytes; integers: value - minimum in
// bitsNeeded(minimum, maximum) bits, LSB first). The streams are cut into packets of at most
// ~60 KB in step: packet k holds records [r0, r1) and, of each stream, the bytes
// [floor(r0 * bits / 8), floor(r1 * bits / 8)) (the last one up to the stream's end), so the
// concatenated buffers are the streams again, as the standard's decoders read them. Every scan
// has at least one data packet (libE57Format's reader expects one even for zero records). The
// logical bytes are then cut into 1020-byte pages, each followed by its CRC-32C, big-endian.
//
// Streaming (E57Writer): each scan's section is cut into pages and written as soon as it is
// encoded, so only one scan's records and streams are in memory at a time; the header on page 0
// (which needs the XML's offset) is filled in by close(), which rewrites that page with its CRC.
//
// Cost: O(points) time; per scan about 55 bytes a record while it is encoded (the records in
// double, the bit streams, the section's logical bytes), nothing of the scans before it.
//
// Reference: ASTM E2807-11; libE57Format's CheckedFile.cpp and Packet.cpp for the page checksum
// byte order and the packet layout.

#include <voxnav/io/e57.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

#include <voxnav/core/memory.h>
#include <voxnav/io/atomic_file.h>

#include "e57_format.h"
#include "file_bytes.h"

namespace voxnav::io {

using namespace e57detail;

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// A little-endian bit stream (LSB first). Bits gather in a 64-bit accumulator and go out a whole
/// byte at a time; finish() writes the last, partial byte.
struct BitWriter {
  std::vector<std::uint8_t> bytes;
  std::uint64_t bits = 0;  // bits put in all
  void put(std::uint64_t value, int n) {
    if (n > 56) {  // more than the accumulator can take beside a partial byte
      put(value & 0xffffffffu, 32);
      put(value >> 32, n - 32);
      return;
    }
    bits += static_cast<std::uint64_t>(n);
    if (pending_ == 0 && n % 8 == 0) {  // whole bytes (a byte-wide integer field): little-endian, straight out
      for (int i = 0; i < n; i += 8) bytes.push_back(static_cast<std::uint8_t>(value >> i));
      return;
    }
    acc_ |= (value & ((std::uint64_t{1} << n) - 1u)) << pending_;
    pending_ += n;
    for (; pending_ >= 8; pending_ -= 8, acc_ >>= 8) bytes.push_back(static_cast<std::uint8_t>(acc_));
  }
  void finish() {
    if (pending_ > 0) bytes.push_back(static_cast<std::uint8_t>(acc_));
    acc_ = 0;
    pending_ = 0;
  }

 private:
  std::uint64_t acc_ = 0;  // bits not yet in `bytes` (fewer than 8 between calls)
  int pending_ = 0;
};

struct OutField {
  std::string xml;  // the prototype element
  int bits = 0;     // per record
  BitWriter stream;
};

/// The records of one scan, returns first, then (with writeMisses) misses: local coordinates, made
/// from the scan when asked rather than held (24 bytes a record), or spherical values, held because
/// they take three trigonometric calls; and the invalid states (0 a return, 1 a miss).
class Records {
 public:
  Records(const ScanCloud& scan, const E57WriteOptions& o)
      : scan_(scan),
        Rt_(scan.pose.orientation.normalized().toRotationMatrix().transpose()),
        t_(scan.pose.position),
        size_(scan.points.size() + (o.writeMisses ? scan.misses.size() : 0)) {
    if (o.coordinates != E57Coordinates::Spherical) return;
    spherical_.reserve(size_);
    for (std::size_t i = 0; i < size_; ++i) {
      const Eigen::Vector3d q = local(i);
      if (i < scan_.points.size()) {
        const double range = q.norm();
        const double el = range > 0.0 ? std::asin(std::clamp(q.z() / range, -1.0, 1.0)) : 0.0;
        spherical_.emplace_back(range, std::atan2(q.y(), q.x()), el);
      } else {
        spherical_.emplace_back(0.0, std::atan2(q.y(), q.x()), std::asin(std::clamp(q.z(), -1.0, 1.0)));
      }
    }
  }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] Eigen::Vector3d value(std::size_t i) const { return spherical_.empty() ? local(i) : spherical_[i]; }
  [[nodiscard]] int state(std::size_t i) const { return i < scan_.points.size() ? 0 : 1; }

 private:
  /// A return in the scanner frame, or a miss's unit direction there.
  [[nodiscard]] Eigen::Vector3d local(std::size_t i) const {
    const std::size_t n = scan_.points.size();
    if (i < n) return Rt_ * (scan_.points[i].cast<double>() - t_);
    return (Rt_ * scan_.misses[i - n].cast<double>()).normalized();
  }
  const ScanCloud& scan_;
  Eigen::Matrix3d Rt_;
  Eigen::Vector3d t_;
  std::size_t size_;
  std::vector<Eigen::Vector3d> spherical_;
};

std::vector<OutField> encode(const Records& r, const E57WriteOptions& o) {
  static const char* const kCartesian[] = {"cartesianX", "cartesianY", "cartesianZ"};
  static const char* const kSpherical[] = {"sphericalRange", "sphericalAzimuth", "sphericalElevation"};
  const bool spherical = o.coordinates == E57Coordinates::Spherical;
  std::vector<OutField> fields(4);
  for (int a = 0; a < 3; ++a) {
    OutField& f = fields[static_cast<std::size_t>(a)];
    const std::string name = spherical ? kSpherical[a] : kCartesian[a];
    if (o.coordinates == E57Coordinates::CartesianScaled) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (std::size_t i = 0; i < r.size(); ++i) {
        const double v = r.value(i)[a];
        lo = std::min(lo, v), hi = std::max(hi, v);
      }
      if (r.empty()) lo = hi = 0.0;
      const auto rawLo = static_cast<std::int64_t>(std::floor(lo / o.scale)) - 1;
      const auto rawHi = static_cast<std::int64_t>(std::ceil(hi / o.scale)) + 1;
      f.bits = bitsNeeded(rawLo, rawHi);
      f.xml = "<" + name + " type=\"ScaledInteger\" minimum=\"" + std::to_string(rawLo) + "\" maximum=\"" +
              std::to_string(rawHi) + "\" scale=\"" + num(o.scale) + "\" offset=\"0\"/>";
      for (std::size_t i = 0; i < r.size(); ++i) {
        const auto raw = static_cast<std::int64_t>(std::llround(r.value(i)[a] / o.scale));
        f.stream.put(static_cast<std::uint64_t>(raw - rawLo), f.bits);
      }
    } else {
      f.bits = o.doublePrecision ? 64 : 32;
      // No minimum / maximum: optional for Floats (they default to the type's range).
      f.xml = "<" + name + " type=\"Float\"" + (o.doublePrecision ? "" : " precision=\"single\"") + "/>";
      // Whole bytes, little-endian, written straight into the stream (the stream starts empty, so
      // byte-aligned: what BitWriter::put would write, value by value).
      const std::size_t width = o.doublePrecision ? 8 : 4;
      resizeOnHugePages(f.stream.bytes, r.size() * width);
      std::uint8_t* out = f.stream.bytes.data();
      for (std::size_t i = 0; i < r.size(); ++i, out += width) {
        const double x = r.value(i)[a];
        std::uint64_t raw = 0;
        if (o.doublePrecision) {
          std::memcpy(&raw, &x, sizeof x);
        } else {
          const auto single = static_cast<float>(x);
          std::uint32_t raw32;
          std::memcpy(&raw32, &single, sizeof raw32);
          raw = raw32;
        }
        for (std::size_t b = 0; b < width; ++b) out[b] = static_cast<std::uint8_t>(raw >> (8 * b));
      }
      f.stream.bits = static_cast<std::uint64_t>(r.size()) * static_cast<std::uint64_t>(f.bits);
    }
  }
  OutField& s = fields[3];
  s.bits = bitsNeeded(0, 2);
  s.xml = std::string("<") + (spherical ? "sphericalInvalidState" : "cartesianInvalidState") +
          " type=\"Integer\" minimum=\"0\" maximum=\"2\"/>";
  s.stream.bytes.reserve(r.size() * static_cast<std::size_t>(s.bits) / 8 + 1);
  for (std::size_t i = 0; i < r.size(); ++i) s.stream.put(static_cast<std::uint64_t>(r.state(i)), s.bits);
  for (OutField& f : fields) f.stream.finish();
  return fields;
}

void align4(std::vector<std::uint8_t>& L) {
  while (L.size() % 4 != 0) L.push_back(0);
}

/// Appends one CompressedVector section to L, whose first byte is at logical offset `base` (a
/// multiple of 4); returns the section's physical offset.
std::uint64_t appendSection(std::vector<std::uint8_t>& L, std::uint64_t base, std::vector<OutField>& fields,
                            std::size_t records) {
  align4(L);
  const std::size_t start = L.size();
  L.resize(start + kSectionHeaderSize, 0);
  L[start] = kCompressedVectorSection;
  std::uint64_t bitsPerRecord = 0;
  for (const OutField& f : fields) bitsPerRecord += static_cast<std::uint64_t>(f.bits);
  const std::size_t perPacket = static_cast<std::size_t>(
      std::max<std::uint64_t>(1, (60000ull * 8ull) / std::max<std::uint64_t>(1, bitsPerRecord)));
  auto boundary = [&](const OutField& f, std::size_t r) -> std::size_t {
    if (r >= records) return f.stream.bytes.size();
    return static_cast<std::size_t>((static_cast<std::uint64_t>(r) * static_cast<std::uint64_t>(f.bits)) / 8u);
  };
  std::size_t streamBytes = 0;
  for (const OutField& f : fields) streamBytes += f.stream.bytes.size();
  L.reserve(L.size() + streamBytes + (records / perPacket + 1) * (8 + 2 * fields.size()));
  adviseHugePages(L.data(), L.capacity());
  const std::size_t firstPacket = L.size();
  std::size_t r0 = 0;
  do {
    const std::size_t r1 = std::min(records, r0 + perPacket);
    const std::size_t packetStart = L.size();
    L.push_back(kDataPacket);
    L.push_back(0);
    putLE<std::uint16_t>(L, 0);  // length - 1, set below
    putLE<std::uint16_t>(L, static_cast<std::uint16_t>(fields.size()));
    for (const OutField& f : fields)
      putLE<std::uint16_t>(L, static_cast<std::uint16_t>(boundary(f, r1) - boundary(f, r0)));
    for (const OutField& f : fields) {
      L.insert(L.end(), f.stream.bytes.begin() + static_cast<std::ptrdiff_t>(boundary(f, r0)),
               f.stream.bytes.begin() + static_cast<std::ptrdiff_t>(boundary(f, r1)));
    }
    align4(L);
    setLE<std::uint16_t>(L, packetStart + 2, static_cast<std::uint16_t>(L.size() - packetStart - 1));
    r0 = r1;
  } while (r0 < records);
  setLE<std::uint64_t>(L, start + 8, static_cast<std::uint64_t>(L.size() - start));
  setLE<std::uint64_t>(L, start + 16, logicalToPhysical(base + firstPacket));
  setLE<std::uint64_t>(L, start + 24, 0);  // no index packet
  return logicalToPhysical(base + start);
}

std::string guidFor(const std::string& path, std::size_t i) {
  const std::size_t h =
      std::hash<std::string>{}(std::filesystem::path(path).filename().string() + "#" + std::to_string(i));
  char buf[64];
  std::snprintf(buf, sizeof buf, "{voxnav-%016zx-%zu}", h, i);
  return buf;
}

/// Logical bytes as checked pages: 1020 bytes each and their CRC-32C.
std::vector<std::uint8_t> toPages(const std::uint8_t* logical, std::size_t size) {
  const std::size_t pages = (size + kLogicalPage - 1) / kLogicalPage;
  std::vector<std::uint8_t> physical(pages * kPhysicalPage, 0);
  for (std::size_t p = 0; p < pages; ++p) {
    const std::size_t from = p * kLogicalPage;
    std::memcpy(physical.data() + p * kPhysicalPage, logical + from, std::min<std::size_t>(kLogicalPage, size - from));
  }
  fixE57PageChecksums(physical);
  return physical;
}

}  // namespace

struct E57Writer::Impl {
  std::string path;
  E57WriteOptions options;
  AtomicFile file;
  detail::FileSink sink;
  std::vector<std::uint8_t> pending;  ///< logical bytes not yet written, from logical offset `flushed`
  std::uint64_t flushed = 0;
  std::vector<std::uint8_t> firstPage;  ///< page 0's logical bytes once written: rewritten with the header by close()
  std::string data3D;
  std::size_t scans = 0;
  Impl(const std::string& p, const E57WriteOptions& o) : path(p), options(o), file(p), sink(file.tempPath(), p) {}

  /// Writes the whole pages of `pending` (all of it, padded, when `last`).
  void flush(bool last) {
    const std::size_t pages = last ? (pending.size() + kLogicalPage - 1) / kLogicalPage : pending.size() / kLogicalPage;
    if (pages == 0) return;
    const std::size_t bytes = std::min<std::size_t>(pages * kLogicalPage, pending.size());
    if (flushed == 0) firstPage.assign(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(kLogicalPage, bytes)));
    // A thousand pages at a time: the checked copy stays a megabyte, not the size of a scan.
    constexpr std::size_t kPagesAtATime = 1024;
    for (std::size_t done = 0; done < bytes; done += kPagesAtATime * kLogicalPage) {
      const std::vector<std::uint8_t> physical =
          toPages(pending.data() + done, std::min<std::size_t>(kPagesAtATime * kLogicalPage, bytes - done));
      sink.write(physical.data(), physical.size());
    }
    pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(bytes));
    flushed += pages * kLogicalPage;
  }
};

E57Writer::E57Writer(const std::string& path, const E57WriteOptions& options) {
  if (options.coordinates == E57Coordinates::CartesianScaled && !(options.scale > 0.0)) {
    throw std::invalid_argument("writeE57: " + path + ": the ScaledInteger scale must be positive");
  }
  impl_ = std::make_unique<Impl>(path, options);
  impl_->pending.assign(kFileHeaderSize, 0);  // the header, written by close()
}

E57Writer::~E57Writer() = default;

void E57Writer::add(const ScanCloud& scan) {
  Impl& w = *impl_;
  const std::size_t i = w.scans++;
  std::vector<OutField> fields;
  std::size_t records = 0;
  {
    const Records r(scan, w.options);
    records = r.size();
    fields = encode(r, w.options);
  }
  const std::uint64_t offset = appendSection(w.pending, w.flushed, fields, records);
  std::string prototype;
  for (const OutField& f : fields) prototype += "          " + f.xml + "\n";
  fields.clear();
  w.flush(false);
  const Eigen::Quaterniond q = scan.pose.orientation.normalized();
  const Eigen::Vector3d& t = scan.pose.position;
  std::string& d = w.data3D;
  d += "    <vectorChild type=\"Structure\">\n";
  d += "      <guid type=\"String\">" + xmlEscape(guidFor(w.path, i)) + "</guid>\n";
  d += "      <name type=\"String\">" + xmlEscape(scan.name) + "</name>\n";
  d += "      <pose type=\"Structure\">\n        <rotation type=\"Structure\">\n";
  d += "          <w type=\"Float\">" + num(q.w()) + "</w>\n          <x type=\"Float\">" + num(q.x()) +
       "</x>\n          <y type=\"Float\">" + num(q.y()) + "</y>\n          <z type=\"Float\">" + num(q.z()) + "</z>\n";
  d += "        </rotation>\n        <translation type=\"Structure\">\n";
  d += "          <x type=\"Float\">" + num(t.x()) + "</x>\n          <y type=\"Float\">" + num(t.y()) +
       "</y>\n          <z type=\"Float\">" + num(t.z()) + "</z>\n";
  d += "        </translation>\n      </pose>\n";
  d += "      <points type=\"CompressedVector\" fileOffset=\"" + std::to_string(offset) + "\" recordCount=\"" +
       std::to_string(records) + "\">\n        <prototype type=\"Structure\">\n";
  d += prototype;
  d += "        </prototype>\n        <codecs type=\"Vector\" allowHeterogeneousChildren=\"1\"></codecs>\n";
  d += "      </points>\n    </vectorChild>\n";
}

void E57Writer::close() {
  Impl& w = *impl_;
  const std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<e57Root type=\"Structure\" xmlns=\"http://www.astm.org/COMMIT/E57/2010-e57-v1.0\">\n"
      "  <formatName type=\"String\"><![CDATA[ASTM E57 3D Imaging Data File]]></formatName>\n"
      "  <guid type=\"String\">" +
      xmlEscape(guidFor(w.path, w.scans + 1000000)) +
      "</guid>\n"
      "  <versionMajor type=\"Integer\">1</versionMajor>\n"
      "  <versionMinor type=\"Integer\">0</versionMinor>\n"
      "  <e57LibraryVersion type=\"String\">voxnav</e57LibraryVersion>\n"
      "  <coordinateMetadata type=\"String\"></coordinateMetadata>\n"
      "  <data3D type=\"Vector\" allowHeterogeneousChildren=\"1\">\n" +
      w.data3D +
      "  </data3D>\n"
      "  <images2D type=\"Vector\" allowHeterogeneousChildren=\"1\"></images2D>\n"
      "</e57Root>\n";
  align4(w.pending);
  const std::uint64_t xmlLogical = w.flushed + w.pending.size();
  w.pending.insert(w.pending.end(), xml.begin(), xml.end());
  const std::uint64_t pages = (w.flushed + w.pending.size() + kLogicalPage - 1) / kLogicalPage;

  std::vector<std::uint8_t> header(kFileHeaderSize, 0);
  std::memcpy(header.data(), "ASTM-E57", 8);
  setLE<std::uint32_t>(header, 8, 1);
  setLE<std::uint32_t>(header, 12, 0);
  setLE<std::uint64_t>(header, 16, pages * kPhysicalPage);
  setLE<std::uint64_t>(header, 24, logicalToPhysical(xmlLogical));
  setLE<std::uint64_t>(header, 32, xml.size());
  setLE<std::uint64_t>(header, 40, kPhysicalPage);
  if (w.flushed == 0) std::copy(header.begin(), header.end(), w.pending.begin());
  w.flush(true);
  if (w.firstPage.size() >= kFileHeaderSize) {  // page 0 was written with a blank header: again, with it
    std::copy(header.begin(), header.end(), w.firstPage.begin());
    const std::vector<std::uint8_t> page = toPages(w.firstPage.data(), w.firstPage.size());
    w.sink.writeAt(0, page.data(), kPhysicalPage);
  }
  w.sink.close();
  w.file.commit();
}

void writeE57(const std::string& path, const std::vector<ScanCloud>& scans, const E57WriteOptions& options) {
  E57Writer writer(path, options);
  for (const ScanCloud& scan : scans) writer.add(scan);
  writer.close();
}

}  // namespace voxnav::io
