#pragma once
// Range images made in tests: a filled image and a writable element.

#include <cstddef>

#include <voxnav/sensor/scan_result.h>

namespace voxnav::test {

/// rows x columns ranges, every one `value` (m; NaN: no return).
inline RangeImage filled(int rows, int columns, float value) {
  RangeImage im;
  im.rows = rows;
  im.columns = columns;
  im.range.assign(static_cast<std::size_t>(rows) * static_cast<std::size_t>(columns), value);
  return im;
}

/// The range of beam (r, c), row-major as RangeImage::at, writable.
inline float& at(RangeImage& im, int r, int c) {
  return im.range[static_cast<std::size_t>(r) * static_cast<std::size_t>(im.columns) + static_cast<std::size_t>(c)];
}

}  // namespace voxnav::test
