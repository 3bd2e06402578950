#pragma once
/// \file range_image.h
/// \brief Range images as pictures (the paper's Fig. 3) and as 16-bit PNG data files.
///
/// Two files per scan:
///  - writeRangePng16(): the data. A single-channel 16-bit PNG, one pixel per beam in the range
///    image's own layout (row 0 = highest elevation at the top, column 0 = the first azimuth at
///    the left, scanner.h), value = range in millimetres rounded to the nearest, 0 = no return,
///    ranges above 65.535 m clamped to 65535. Opens in any image tool; numpy:
///    `cv2.imread(p, cv2.IMREAD_UNCHANGED) / 1000.0`.
///  - renderRangeImage(): a picture for people. Range on a colour map over [0, max range] with a
///    colour bar in metres, beams without a return in a neutral grey, the station name as the
///    title and, when the scanner is given, azimuth / elevation axes in degrees.

#include <cmath>
#include <string>

#include <voxnav/render/colouring.h>
#include <voxnav/render/image.h>
#include <voxnav/sensor/scan_result.h>

namespace voxnav {

struct RangeImageView {
  ColourMap colourMap = ColourMap::Turbo;
  /// Range at the top of the colour map (m); NaN: the largest range in the image.
  double maxRange = NAN;
  /// Width of the range image part of the picture (px). 0: the columns magnified by a whole
  /// factor to about 1400 px (720 columns: 2 px each), or reduced to 1800 px when there are more
  /// than 2000 columns (the nearest beam per pixel). Rows keep the angular aspect when the scanner
  /// is given (elevation step / azimuth step), else pixels are square.
  int width = 0;
  /// The scanner that took the image: labels the axes in degrees. Borrowed; may be null.
  const ScannerModel* scanner = nullptr;
  /// true: column 0 on the right, so the picture shows the room as seen standing at the scanner
  /// and turning round (azimuth grows counter-clockwise, i.e. to the left). false: the data
  /// layout (column 0 on the left), a mirror image of the room, as in writeRangePng16.
  bool asSeen = true;
  std::string title;  ///< e.g. the station name (ASCII)
};

/// The colour of beams without a return in renderRangeImage().
inline constexpr Rgb kNoReturnGrey{150, 150, 150};

/// A picture of `image` (see the file comment). Throws std::invalid_argument when
/// image.range.size() != rows * columns, for an empty image, or a bad view (width < 0 or above
/// 20000, a non-positive maxRange).
[[nodiscard]] Image renderRangeImage(const RangeImage& image, const RangeImageView& view = {});

/// Writes `image` as a 16-bit greyscale PNG of millimetres (see the file comment), atomically
/// (a temporary name in the same directory, renamed into place). Throws std::invalid_argument for
/// an inconsistent or empty image, std::runtime_error naming `path` when it cannot be written.
void writeRangePng16(const std::string& path, const RangeImage& image);

/// Reads a PNG written by writeRangePng16() back (16-bit single channel; 0 becomes NaN, other
/// values millimetres to metres). Throws InputError naming the file when it is missing, not a
/// PNG or not 16-bit single channel.
[[nodiscard]] RangeImage readRangePng16(const std::string& path);

/// The range image as data: a single-channel float32 TIFF, one pixel per beam in the range image's
/// layout, metres, NaN where the beam returned nothing (written atomically).
void writeRangeTiff(const std::string& path, const RangeImage& image);
/// Reads a TIFF written by writeRangeTiff(); InputError naming the file otherwise.
[[nodiscard]] RangeImage readRangeTiff(const std::string& path);

}  // namespace voxnav
