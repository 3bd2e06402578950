#pragma once
/// \file e57.h
/// \brief ASTM E57 files (E2807-11): our own reader and a small writer, no library.
///
/// What is read: every child of `/data3D` becomes a ScanCloud. Its `pose` (`rotation` quaternion
/// w, x, y, z and `translation` x, y, z; identity when absent) maps the scan's local frame to the
/// file's frame, which is our world (metres; E57 is right-handed, and we take its z as up). Its
/// `points` CompressedVector is decoded with its `prototype`:
///  - coordinates `cartesianX/Y/Z` or `sphericalRange/Azimuth/Elevation` (radians; azimuth
///    counter-clockwise from +x, elevation above the xy plane, as scanner.h), as Float (single or
///    double), ScaledInteger or Integer; cartesian wins when both are there;
///  - `cartesianInvalidState` / `sphericalInvalidState` (Integer; absent = 0): 0 a return, 1 a
///    beam whose direction is known but whose range is not (a "miss": its world direction is kept),
///    2 an invalid record (dropped);
///  - every other field (intensity, colour, row/column index, time stamps, return counts,
///    extension fields such as `nor:normalX`) is decoded and ignored.
/// Images (`/images2D`), blobs and all other metadata are ignored.
///
/// What is checked: the file header (`ASTM-E57`, version 1, page size 1024, the physical length
/// against the file's size); every 1024-byte page's CRC-32C (Castagnoli, stored big-endian in its
/// last 4 bytes) as the page is read; the XML; each binary section's header, packet types and
/// lengths, bytestream counts; that the records add up to `recordCount`. Any failure throws
/// InputError naming the file and what was wrong (for the XML, "XML line N").
///
/// Layout notes (from ASTM E2807 and libE57Format, CheckedFile.cpp, Packet.cpp, Decoder.cpp):
/// a logical byte offset L lives at physical offset (L / 1020) * 1024 + L % 1020. Header offsets
/// and `fileOffset` attributes are physical. A CompressedVector section is a 32-byte header
/// (id 1, logical length, physical offset of the first data packet, of the index packet) and
/// packets: data (type 1: a 6-byte header, one uint16 length per bytestream, the buffers),
/// index (type 0) and empty (type 2), each a multiple of 4 bytes and at most 64 KiB. There is one
/// bytestream per prototype field, in prototype order; each is one continuous little-endian bit
/// stream across packets: Integer / ScaledInteger values are stored as value - minimum in
/// ceil(log2(maximum - minimum + 1)) bits (none when minimum = maximum), LSB first; Floats as
/// IEEE 4 or 8 bytes; Strings with a 1- or 8-byte length prefix.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav::io {

/// What the reader found in one `/data3D` child.
struct E57ScanInfo {
  std::string name;                 ///< `name`, else the file stem (with `_<i>` when several)
  std::string guid;                 ///< `guid` (empty when absent)
  bool hasPose = false;             ///< whether a `pose` element was there
  std::vector<std::string> fields;  ///< the prototype's fields, in bytestream order
  std::uint64_t records = 0;        ///< recordCount
  std::size_t returns = 0;          ///< records that became points
  std::size_t misses = 0;           ///< records with invalid state 1 (direction only)
  std::size_t invalid = 0;          ///< records dropped: state 2, non-finite, or direction-only with a zero direction
};

/// Reads every scan of an E57 file.
/// \param[in]  path the .e57 file.
/// \param[out] info when not null, one entry per scan (same order as the result).
/// \return one ScanCloud per `/data3D` child (world returns, pose, miss directions; maxRange 0);
///         empty when the file has no `/data3D`. Throws InputError naming the file and the fault.
[[nodiscard]] std::vector<ScanCloud> readE57(const std::string& path, std::vector<E57ScanInfo>* info = nullptr);

/// How writeE57 stores coordinates.
enum class E57Coordinates {
  CartesianFloat,   ///< cartesianX/Y/Z as Float (single or double precision)
  CartesianScaled,  ///< cartesianX/Y/Z as ScaledInteger with E57WriteOptions::scale (bit-packed)
  Spherical,        ///< sphericalRange/Azimuth/Elevation as Float
};

struct E57WriteOptions {
  E57Coordinates coordinates = E57Coordinates::CartesianFloat;
  bool doublePrecision = false;  ///< Float fields as double (else single)
  double scale = 1e-4;           ///< ScaledInteger resolution (m), for CartesianScaled
  bool writeMisses = true;       ///< misses as records with invalid state 1 (unit direction / range 0)
};

/// Writes `scans` as one E57 file (atomically): per scan a `/data3D` child with its name, a guid,
/// its pose, and a points CompressedVector in the scan's local frame (p_local = R^T (p - t)),
/// returns with invalid state 0 and, with writeMisses, misses with invalid state 1; every page
/// with its CRC-32C. Readable by libE57Format and by readE57.
/// Throws std::invalid_argument for a non-positive scale; std::runtime_error when the file cannot
/// be written.
/// \param[in] path    the output file.
/// \param[in] scans   the scans (world frame, as read or simulated).
/// \param[in] options the coordinate encoding.
void writeE57(const std::string& path, const std::vector<ScanCloud>& scans, const E57WriteOptions& options = {});

/// writeE57 one scan at a time: each scan is encoded and written when it is added, so a file of
/// many scans never holds more than one in memory (`voxnav simulate --formats e57`). Nothing
/// appears at `path` unless close() succeeds (atomic_file.h).
/// \code
///   io::E57Writer out("scans.e57");
///   for (const Station& s : stations) out.add(scanCloudFrom(simulate(s)));
///   out.close();
/// \endcode
class E57Writer {
 public:
  /// Throws std::invalid_argument for a non-positive scale, std::runtime_error when `path`
  /// cannot be created.
  explicit E57Writer(const std::string& path, const E57WriteOptions& options = {});
  ~E57Writer();
  E57Writer(const E57Writer&) = delete;
  E57Writer& operator=(const E57Writer&) = delete;
  /// Encodes and writes one scan as the next `/data3D` child.
  void add(const ScanCloud& scan);
  /// Writes the XML and the header and renames the file into place.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78, initial and final XOR 0xFFFFFFFF), the
/// checksum of E57 pages ("123456789" gives 0xE3069283).
[[nodiscard]] std::uint32_t crc32c(const std::uint8_t* data, std::size_t size);

/// Recomputes the checksum of every 1024-byte page of an E57 file image in place: for tools and
/// tests that patch a file's bytes. A trailing partial page is left alone.
void fixE57PageChecksums(std::vector<std::uint8_t>& fileBytes);

}  // namespace voxnav::io
