#pragma once
/// \file compose.h
/// \brief Several pictures laid out as one: rows of panels side by side (the office demo's
///        figures, one panel per storey).

#include <vector>

#include <voxnav/core/image.h>

namespace voxnav {

/// The panels of `rows` laid out in one image: row r holds rows[r] left to right, top-aligned,
/// with `gap` pixels of `background` between panels, between rows and around the whole. The image
/// is as wide as the widest row (gap + sum of (panel width + gap)); each row is as high as its
/// highest panel. The panels are borrowed for the call (none may be null).
/// \param[in] rows       the panels, row by row; an empty row takes only its gap.
/// \param[in] gap        pixels (>= 0) between and around the panels.
/// \param[in] background the colour of the gaps and of the space right of or below smaller panels.
/// Throws std::invalid_argument for a negative gap or a null panel.
[[nodiscard]] Image composeRows(const std::vector<std::vector<const Image*>>& rows, int gap = 16,
                                Rgb background = Rgb{255, 255, 255});

}  // namespace voxnav
