#pragma once
/// \file nrrd.h
/// \brief Dense grids as NRRD files (http://teem.sourceforge.net/nrrd/format.html), the voxnav
///        model format: they open in 3D Slicer, ParaView, ITK and pynrrd.
///
/// What is written (NRRD0004, one file, header then data):
/// \code
///   NRRD0004
///   # voxnav grid: 519 x 674 x 196 voxels of 0.05 m at (0, 0, 0); space origin is the centre of voxel (0,0,0)
///   type: uint8
///   dimension: 3
///   space: right-anterior-superior
///   sizes: 519 674 196
///   space directions: (0.05,0,0) (0,0.05,0) (0,0,0.05)
///   kinds: domain domain domain
///   endian: little
///   encoding: gzip
///   space origin: (0.025,0.025,0.025)
///   voxnav_grid_origin:=(0,0,0)
///   voxnav_classes:=air/hard
///
///   <data, x fastest>
/// \endcode
///
/// **Origin convention.** NRRD's `space origin` is the position of the *centre* of the first
/// sample, while GridGeometry::origin is the *corner* of voxel (0,0,0). The writer stores
/// `origin + 0.5 * voxelSize` and the reader subtracts it again. Because that subtraction can be
/// one ulp off, the writer also stores the exact corner as `voxnav_grid_origin:=(x,y,z)`; the
/// reader uses it when it agrees with `space origin` to within 1e-6 voxel, and otherwise (another
/// tool has moved the volume) follows `space origin`. Numbers are printed in the shortest form
/// that reads back to the same double, so round trips preserve the geometry bit for bit. The key
/// is part of the geometry: readers remove it from the key/values, writers replace any given one.
///
/// **The space.** World coordinates are the file's space coordinates, whatever anatomical name
/// the `space` field gives them (voxnav writes right-anterior-superior, i.e. x, y, z with z up);
/// `space units` is ignored (voxnav's unit is the metre). voxnav needs axis-aligned cubic voxels:
/// `space directions` must be (s,0,0) (0,s,0) (0,0,s) with one s > 0. A file without space
/// directions but with `spacings` uses those (they must be equal); a file with neither has
/// 1 m voxels and, without `space origin`, the centre of sample 0 at the world origin.
///
/// **What the reader accepts.** Versions NRRD0001..NRRD0005; types uint8, uint16, uint32 and
/// float (with NRRD's synonyms such as `uchar`, `unsigned short`); encodings raw and gzip;
/// little- or big-endian data; attached data only (detached headers, `.nhdr` with `data file`,
/// are refused with a message saying so). Comments and unknown fields are ignored; a line that
/// is neither a field, a key/value nor a comment is an error with its line number.
/// Trailing data: a raw file longer than the header's sizes imply is refused (the sizes or type
/// are wrong); for gzip the decompressed stream must hold exactly the expected bytes, and bytes
/// after the end of the gzip stream are ignored.
///
/// Errors in a file throw voxnav::InputError naming the file (and the header line for header
/// problems). A grid above the memory budget throws MemoryLimitError before any data is read.
/// Write failures throw std::runtime_error naming the path; outputs are atomic (atomic_file.h).

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include <voxnav/core/dense_grid.h>
#include <voxnav/core/voxel_class.h>

namespace voxnav::io {

enum class NrrdEncoding { Raw, Gzip };
enum class ScalarType { UInt8, UInt16, UInt32, Float32 };

/// "uint8", "uint16", "uint32", "float" (the NRRD type names voxnav writes).
/// \param[in] type the scalar type.
[[nodiscard]] const char* scalarTypeName(ScalarType type);
/// Bytes per value: 1, 2, 4, 4.
/// \param[in] type the scalar type.
[[nodiscard]] std::size_t scalarTypeSize(ScalarType type);
/// "raw" or "gzip".
/// \param[in] encoding the encoding.
[[nodiscard]] const char* nrrdEncodingName(NrrdEncoding encoding);

/// The ScalarType of T, for T in uint8_t, uint16_t, uint32_t, float.
template <typename T>
[[nodiscard]] constexpr ScalarType scalarTypeOf();
template <> [[nodiscard]] constexpr ScalarType scalarTypeOf<std::uint8_t>() { return ScalarType::UInt8; }
template <> [[nodiscard]] constexpr ScalarType scalarTypeOf<std::uint16_t>() { return ScalarType::UInt16; }
template <> [[nodiscard]] constexpr ScalarType scalarTypeOf<std::uint32_t>() { return ScalarType::UInt32; }
template <> [[nodiscard]] constexpr ScalarType scalarTypeOf<float>() { return ScalarType::Float32; }

/// What a NRRD header says, converted to voxnav's conventions.
struct NrrdInfo {
  GridGeometry geometry;                           ///< origin is the corner of voxel (0,0,0) (m)
  ScalarType type = ScalarType::UInt8;
  NrrdEncoding encoding = NrrdEncoding::Raw;
  bool bigEndian = false;                          ///< byte order of the data in the file
  std::map<std::string, std::string> keyValues;    ///< `key:=value` lines, unescaped
  std::size_t dataOffset = 0;                      ///< bytes from the start of the file to the data

  /// Bytes of the decoded data: voxelCount() * scalarTypeSize(type).
  [[nodiscard]] std::size_t dataBytes() const { return geometry.voxelCount() * scalarTypeSize(type); }
};

/// Reads and validates the header only (cheap: the data is not touched).
/// \param[in] path a .nrrd file.
/// \return the header; throws InputError(path, message, line) for a bad header.
[[nodiscard]] NrrdInfo readNrrdInfo(const std::string& path);

/// Writes `grid` as a NRRD file, atomically.
/// \param[in] path      the output file (conventionally `.nrrd`).
/// \param[in] grid      the grid; its geometry becomes sizes / space directions / space origin.
/// \param[in] keyValues extra `key:=value` lines (keys non-empty, without ":=" or newlines, else
///                      std::invalid_argument; values may hold anything, newlines and
///                      backslashes are escaped as NRRD specifies).
/// \param[in] encoding  Gzip (default; zlib level 1, streamed) or Raw (one write, no copy).
template <typename T>
void writeNrrd(const std::string& path, const DenseGrid<T>& grid,
               const std::map<std::string, std::string>& keyValues = {},
               NrrdEncoding encoding = NrrdEncoding::Gzip);

/// Reads a NRRD file whose type is T (T in uint8_t, uint16_t, uint32_t, float).
/// \param[in]  path      a .nrrd file.
/// \param[out] keyValues when not null, receives the file's `key:=value` lines.
/// \return the grid. Throws InputError for bad files (a different type than T names both),
///         MemoryLimitError when the grid does not fit the budget (before reading data).
template <typename T>
[[nodiscard]] DenseGrid<T> readNrrd(const std::string& path, std::map<std::string, std::string>* keyValues = nullptr);

extern template void writeNrrd<std::uint8_t>(const std::string&, const DenseGrid<std::uint8_t>&,
                                             const std::map<std::string, std::string>&, NrrdEncoding);
extern template void writeNrrd<std::uint16_t>(const std::string&, const DenseGrid<std::uint16_t>&,
                                              const std::map<std::string, std::string>&, NrrdEncoding);
extern template void writeNrrd<std::uint32_t>(const std::string&, const DenseGrid<std::uint32_t>&,
                                              const std::map<std::string, std::string>&, NrrdEncoding);
extern template void writeNrrd<float>(const std::string&, const DenseGrid<float>&,
                                      const std::map<std::string, std::string>&, NrrdEncoding);
extern template DenseGrid<std::uint8_t> readNrrd<std::uint8_t>(const std::string&, std::map<std::string, std::string>*);
extern template DenseGrid<std::uint16_t> readNrrd<std::uint16_t>(const std::string&, std::map<std::string, std::string>*);
extern template DenseGrid<std::uint32_t> readNrrd<std::uint32_t>(const std::string&, std::map<std::string, std::string>*);
extern template DenseGrid<float> readNrrd<float>(const std::string&, std::map<std::string, std::string>*);

/// The key holding the exact corner of voxel (0,0,0): `voxnav_grid_origin:=(x,y,z)` (m).
inline constexpr const char* kGridOriginKey = "voxnav_grid_origin";
/// The key that names a model's class scheme: `voxnav_classes:=air/hard`.
inline constexpr const char* kClassesKey = "voxnav_classes";

/// A model file: the grid, the meaning of its values, and the other key/values.
struct ModelFile {
  VoxelModel grid;
  ClassScheme scheme = ClassScheme::Model;
  std::map<std::string, std::string> keyValues;  ///< every key/value except voxnav_classes
};

/// Reads a uint8 model. A file without `voxnav_classes` is read as air/hard.
/// \param[in] path a .nrrd file of type uint8.
/// \return the model; throws InputError for an unknown scheme name or a value above the
///         scheme's largest class (naming the value and the first voxel holding it).
[[nodiscard]] ModelFile readModel(const std::string& path);

/// Writes a model with `voxnav_classes:=<classSchemeName(scheme)>` (gzip, atomic).
/// \param[in] path   the output file.
/// \param[in] grid   the model; values must be classes of `scheme` (else std::invalid_argument).
/// \param[in] scheme the meaning of the values.
/// \param[in] extra  further key/values; a voxnav_classes entry in it is replaced by `scheme`.
void writeModel(const std::string& path, const VoxelModel& grid, ClassScheme scheme,
                std::map<std::string, std::string> extra = {});

}  // namespace voxnav::io
