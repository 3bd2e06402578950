#pragma once
/// \file range_image.h
/// \brief Range images as pictures (the paper's Fig. 3).
///
/// renderRangeImage() makes a picture for people: range on a colour map over [0, max range] with a
/// colour bar in metres, beams without a return in a neutral grey, the station name as the title
/// and, when the scanner is given, azimuth / elevation axes in degrees. The range image as data
/// (16-bit PNG of millimetres, float32 TIFF of metres) is written and read by io (io/image_file.h).

#include <cmath>
#include <string>

#include <voxnav/core/image.h>
#include <voxnav/render/colouring.h>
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
  /// layout (column 0 on the left), a mirror image of the room, as in io::writeRangePng16.
  bool asSeen = true;
  std::string title;  ///< e.g. the station name (ASCII)
};

/// The colour of beams without a return in renderRangeImage().
inline constexpr Rgb kNoReturnGrey{150, 150, 150};

/// A picture of `image` (see the file comment). Throws std::invalid_argument when
/// image.range.size() != rows * columns, for an empty image, or a bad view (width < 0 or above
/// 20000, a non-positive maxRange).
[[nodiscard]] Image renderRangeImage(const RangeImage& image, const RangeImageView& view = {});

}  // namespace voxnav
