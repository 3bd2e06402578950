#pragma once
/// \file image.h
/// \brief Compatibility header: Rgb and Image now live in core (voxnav/core/image.h), PNG files
///        in io (voxnav/io/image_file.h). Include those instead; this header goes away once every
///        branch has moved.

#include <voxnav/core/image.h>
