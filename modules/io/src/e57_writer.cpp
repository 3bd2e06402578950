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
// Streaming (E57Writer): each scan's section is made packet by packet into a megabyte of pending
// logical bytes, which are cut into checked pages and written out as they fill (every length the
// section and packet headers state follows from the record ranges, so nothing is patched after it
// is written). A Float coordinate's bytes are made from the records packet by packet; only the
// bit-packed streams (the invalid state, ScaledInteger coordinates) are held whole. The header on
// page 0 (which needs the XML's offset) is filled in by close(), which rewrites that page with its
// CRC.
//
// Cost: O(points) time; per scan about 1/4 byte a record (the invalid-state stream; 4-8 bytes a
// coordinate a record more with ScaledInteger, 24 with spherical coordinates, which are held),
// plus two megabytes of pages; nothing of the scans before it. Why: holding each field's stream
// and the section's logical bytes (about 30 bytes a record, 160 MB for a 3600 x 1800 scan, freshly
// mapped) and copying them twice capped the writer at 220 MB/s; streamed it writes about 1 GB/s
// (docs/benchmarks.md).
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
  BitWriter stream;  // the values, bit-packed (none for a Float coordinate: see `direct`)
  /// A Float coordinate (axis 0-2): its whole little-endian bytes are made packet by packet from
  /// the records as the section is written, not held as a stream.
  bool direct = false;
  int axis = 0;
  /// The bytes of the stream before record r (all of them from the last record on).
  [[nodiscard]] std::size_t boundary(std::size_t r, std::size_t records) const {
    if (direct) return std::min(r, records) * static_cast<std::size_t>(bits / 8);
    if (r >= records) return stream.bytes.size();
    return static_cast<std::size_t>((static_cast<std::uint64_t>(r) * static_cast<std::uint64_t>(bits)) / 8u);
  }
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

/// The section's fields: their prototype elements, and the streams of the bit-packed ones (a
/// ScaledInteger coordinate, the invalid state); a Float coordinate's bytes are made as its
/// packets are written (Impl::writeSection).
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
      f.direct = true;
      f.axis = a;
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

std::string guidFor(const std::string& path, std::size_t i) {
  const std::size_t h =
      std::hash<std::string>{}(std::filesystem::path(path).filename().string() + "#" + std::to_string(i));
  char buf[64];
  std::snprintf(buf, sizeof buf, "{voxnav-%016zx-%zu}", h, i);
  return buf;
}

/// Logical bytes as checked pages into `physical` (its memory kept from call to call): 1020 bytes
/// each and their CRC-32C; the last page padded with zeros.
void toPages(const std::uint8_t* logical, std::size_t size, std::vector<std::uint8_t>& physical) {
  const std::size_t pages = (size + kLogicalPage - 1) / kLogicalPage;
  physical.resize(pages * kPhysicalPage);
  for (std::size_t p = 0; p < pages; ++p) {
    const std::size_t from = p * kLogicalPage, n = std::min<std::size_t>(kLogicalPage, size - from);
    std::uint8_t* page = physical.data() + p * kPhysicalPage;
    std::memcpy(page, logical + from, n);
    std::memset(page + n, 0, kPhysicalPage - n);
  }
  fixE57PageChecksums(physical);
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
      toPages(pending.data() + done, std::min<std::size_t>(kPagesAtATime * kLogicalPage, bytes - done), physical);
      sink.write(physical.data(), physical.size());
    }
    pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(bytes));
    flushed += pages * kLogicalPage;
  }

  /// The logical offset of the next byte.
  [[nodiscard]] std::uint64_t position() const { return flushed + pending.size(); }

  /// Writes the whole pages out once a megabyte of logical bytes is pending.
  void maybeFlush() {
    if (pending.size() >= kFlushBytes) flush(false);
  }

  /// Appends one CompressedVector section of the records `r` with `fields` and returns its
  /// physical offset. The packets are made one at a time into `pending`, which is written out a
  /// megabyte at a time: no copy of the section, nor of a Float coordinate's stream, is held. Every
  /// size the headers state is known before a byte is written (packets hold whole records' bytes of
  /// each stream, so their lengths follow from the record ranges).
  std::uint64_t writeSection(const Records& r, const std::vector<OutField>& fields) {
    const std::size_t records = r.size();
    align4(pending);  // `flushed` is a multiple of 1020, so of 4: the logical offset is aligned too
    const std::uint64_t start = position();
    std::uint64_t bitsPerRecord = 0;
    for (const OutField& f : fields) bitsPerRecord += static_cast<std::uint64_t>(f.bits);
    const std::size_t perPacket = static_cast<std::size_t>(
        std::max<std::uint64_t>(1, (60000ull * 8ull) / std::max<std::uint64_t>(1, bitsPerRecord)));
    // Packet k: records [k * perPacket, ...); at least one packet (for zero records too).
    const std::size_t packets = std::max<std::size_t>(1, (records + perPacket - 1) / perPacket);
    auto packetBytes = [&](std::size_t r0, std::size_t r1) {
      std::size_t n = 6 + 2 * fields.size();
      for (const OutField& f : fields) n += f.boundary(r1, records) - f.boundary(r0, records);
      return (n + 3) / 4 * 4;
    };
    std::uint64_t sectionLength = kSectionHeaderSize;
    for (std::size_t k = 0; k < packets; ++k) {
      sectionLength += packetBytes(k * perPacket, std::min(records, (k + 1) * perPacket));
    }
    const std::size_t headerAt = pending.size();
    pending.resize(headerAt + kSectionHeaderSize, 0);
    pending[headerAt] = kCompressedVectorSection;
    setLE<std::uint64_t>(pending, headerAt + 8, sectionLength);
    setLE<std::uint64_t>(pending, headerAt + 16, logicalToPhysical(start + kSectionHeaderSize));
    setLE<std::uint64_t>(pending, headerAt + 24, 0);  // no index packet
    std::vector<Eigen::Vector3d> values;               // a packet's records, for the Float coordinates
    for (std::size_t k = 0; k < packets; ++k) {
      const std::size_t r0 = k * perPacket, r1 = std::min(records, r0 + perPacket);
      const std::size_t packetStart = pending.size(), length = packetBytes(r0, r1);
      pending.push_back(kDataPacket);
      pending.push_back(0);
      putLE<std::uint16_t>(pending, static_cast<std::uint16_t>(length - 1));
      putLE<std::uint16_t>(pending, static_cast<std::uint16_t>(fields.size()));
      for (const OutField& f : fields) {
        putLE<std::uint16_t>(pending, static_cast<std::uint16_t>(f.boundary(r1, records) - f.boundary(r0, records)));
      }
      values.clear();
      for (const OutField& f : fields) {
        if (!f.direct) {
          pending.insert(pending.end(), f.stream.bytes.begin() + static_cast<std::ptrdiff_t>(f.boundary(r0, records)),
                         f.stream.bytes.begin() + static_cast<std::ptrdiff_t>(f.boundary(r1, records)));
          continue;
        }
        if (values.empty()) {
          for (std::size_t i = r0; i < r1; ++i) values.push_back(r.value(i));
        }
        appendFloats(values, f.axis, f.bits == 64);
      }
      pending.resize(packetStart + length, 0);  // to a multiple of 4
      maybeFlush();
    }
    return logicalToPhysical(start);
  }

 private:
  static constexpr std::size_t kFlushBytes = std::size_t{1} << 20;
  std::vector<std::uint8_t> physical;  ///< the checked pages being written (reused)

  /// Coordinate `axis` of `values` as little-endian Floats (8 or 4 bytes each).
  void appendFloats(const std::vector<Eigen::Vector3d>& values, int axis, bool doublePrecision) {
    const std::size_t width = doublePrecision ? 8 : 4, at = pending.size();
    pending.resize(at + values.size() * width);
    std::uint8_t* out = pending.data() + at;
    for (const Eigen::Vector3d& v : values) {
      const double x = v[axis];
      std::uint64_t raw = 0;
      if (doublePrecision) {
        std::memcpy(&raw, &x, sizeof x);
      } else {
        const auto single = static_cast<float>(x);
        std::uint32_t raw32;
        std::memcpy(&raw32, &single, sizeof raw32);
        raw = raw32;
      }
      for (std::size_t b = 0; b < width; ++b) out[b] = static_cast<std::uint8_t>(raw >> (8 * b));
      out += width;
    }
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
  std::uint64_t offset = 0;
  {
    const Records r(scan, w.options);
    records = r.size();
    fields = encode(r, w.options);
    offset = w.writeSection(r, fields);
  }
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
    std::vector<std::uint8_t> page;
    toPages(w.firstPage.data(), w.firstPage.size(), page);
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
