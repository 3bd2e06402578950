#pragma once
/// \file image_file.h
/// \brief Image files: pictures (PNG, and any format OpenCV reads) and range images as data.
///
/// The one place voxnav decodes and encodes image files. Every reader throws InputError naming
/// the file ("cannot open the image: no such file", "cannot read the image (not an image format
/// OpenCV reads, or damaged)"); every writer goes through writeAtomically (atomic_file.h), so a
/// failed write leaves neither a partial file nor a temporary one, and an existing file is replaced
/// only when the new one is complete. OpenCV is used inside src/image_file.cpp only.
///
/// Range images as data (one pixel per beam in the range image's own layout: row 0 = highest
/// elevation at the top, column 0 = the first azimuth at the left, sensor/scanner.h):
///  - 16-bit PNG: a single channel, range in millimetres rounded to the nearest, 0 = no return,
///    ranges above 65.535 m clamped to 65535 (a return never reads as 0). Opens in any image tool;
///    numpy: `cv2.imread(p, cv2.IMREAD_UNCHANGED) / 1000.0`.
///  - float32 TIFF: a single channel, metres, NaN where the beam returned nothing (lossless).

#include <string>

#include <voxnav/core/image.h>
#include <voxnav/sensor/scan_result.h>

namespace voxnav::io {

/// Reads any image OpenCV reads (PNG, TIFF, JPEG, BMP, ...; 8 or 16 bits; grey, grey + alpha,
/// RGB or RGBA) as RGB: alpha is composited onto white (a transparent background is paper), grey
/// becomes (g, g, g), 16-bit values are reduced by rounding v / 257. Throws InputError naming the
/// file when it is missing, a directory, undecodable or of another pixel depth; MemoryLimitError
/// when the pixels would not fit the budget.
[[nodiscard]] Image readImage(const std::string& path);

/// Reads any image OpenCV reads as 8-bit grey: alpha composited onto white, colour to luminance
/// with integer weights 299/587/114 per mille (a neutral grey (g, g, g) keeps exactly its level g),
/// 16-bit values reduced by rounding v / 257, other depths (float TIFFs) stretched to 0..255.
/// Throws InputError naming the file when it is missing, a directory or undecodable;
/// MemoryLimitError when the pixels would not fit the budget. It has the signature of a
/// FloorplanImageReader (builders/floorplan.h): pass io::readGreyImage to read plans from files.
[[nodiscard]] GreyImage readGreyImage(const std::string& path);

/// Writes `image` as an 8-bit RGB PNG, atomically. Throws std::invalid_argument for an empty or
/// inconsistent image or a compression outside -1..9, std::runtime_error naming `path` when it
/// cannot be written (missing directory, no permission, disk full).
/// \param[in] compression zlib level 0 (none, fastest) .. 9 (smallest); -1: OpenCV's default (1).
///                        The pixels are the same whatever the level; only size and time differ.
void writePng(const std::string& path, const Image& image, int compression = -1);
/// Writes `image` as an 8-bit single-channel PNG, atomically; errors as for the RGB form.
void writePng(const std::string& path, const GreyImage& image, int compression = -1);

/// Writes `image` as a 16-bit PNG of millimetres (see the file comment), atomically. Throws
/// std::invalid_argument for an inconsistent or empty image, std::runtime_error naming `path`
/// when it cannot be written.
void writeRangePng16(const std::string& path, const RangeImage& image);
/// Reads a PNG written by writeRangePng16() back (0 becomes NaN, other values millimetres to
/// metres). Throws InputError naming the file when it is missing, not an image or not 16-bit
/// single channel.
[[nodiscard]] RangeImage readRangePng16(const std::string& path);

/// Writes `image` as a single-channel float32 TIFF of metres (NaN: no return), atomically.
/// Errors as for writeRangePng16().
void writeRangeTiff(const std::string& path, const RangeImage& image);
/// Reads a TIFF written by writeRangeTiff(); InputError naming the file otherwise.
[[nodiscard]] RangeImage readRangeTiff(const std::string& path);

}  // namespace voxnav::io
