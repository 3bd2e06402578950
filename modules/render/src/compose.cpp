// Panels copied row by row into one white canvas: O(output pixels).

#include <voxnav/render/compose.h>

#include <algorithm>
#include <stdexcept>

namespace voxnav {

Image composeRows(const std::vector<std::vector<const Image*>>& rows, int gap, Rgb background) {
  if (gap < 0) throw std::invalid_argument("composeRows: gap must be >= 0, got " + std::to_string(gap));
  int width = 0, height = gap;
  std::vector<int> rowHeights;
  for (const auto& row : rows) {
    int w = gap, h = 0;
    for (const Image* im : row) {
      if (im == nullptr) throw std::invalid_argument("composeRows: a panel is null");
      w += im->width + gap;
      h = std::max(h, im->height);
    }
    width = std::max(width, w);
    rowHeights.push_back(h);
    height += h + gap;
  }
  Image out(width, height, background);
  int y = gap;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    int x = gap;
    for (const Image* im : rows[r]) {
      for (int j = 0; j < im->height; ++j) {
        std::copy(im->pixels.begin() + static_cast<std::ptrdiff_t>(j) * im->width,
                  im->pixels.begin() + static_cast<std::ptrdiff_t>(j + 1) * im->width,
                  out.pixels.begin() + static_cast<std::ptrdiff_t>(y + j) * width + x);
      }
      x += im->width + gap;
    }
    y += rowHeights[r] + gap;
  }
  return out;
}

}  // namespace voxnav
