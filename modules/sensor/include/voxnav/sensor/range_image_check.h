#pragma once
/// \file range_image_check.h
/// \brief The one check every writer and picture of a range image makes first.

#include <voxnav/sensor/scan_result.h>

namespace voxnav {

/// Throws std::invalid_argument("<who>: ...") for an empty image (rows or columns <= 0) or a
/// number of ranges other than rows x columns.
void requireConsistentRangeImage(const RangeImage& image, const char* who);

}  // namespace voxnav
