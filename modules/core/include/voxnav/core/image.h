#pragma once
/// \file image.h
/// \brief Pictures in memory: 8-bit RGB (Image) and 8-bit grey (GreyImage).
///
/// Shared by render (which returns Images), builders (which take decoded plan images) and io
/// (which reads and writes them as files, io/image_file.h). Plain values on the standard library:
/// no image library type appears here.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace voxnav {

/// A colour, 8 bits per channel, sRGB.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  [[nodiscard]] bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  [[nodiscard]] bool operator!=(const Rgb& o) const { return !(*this == o); }
};
static_assert(sizeof(Rgb) == 3, "Rgb must be three packed bytes");

/// An RGB image: `pixels` row-major, top row first, so pixel (x, y) (column x from the left,
/// row y from the top) is pixels[x + width * y]. bytes() views the same memory as 3 bytes per
/// pixel (r, g, b), the layout image libraries expect.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<Rgb> pixels;

  Image() = default;
  /// A width x height image filled with `fill`. Throws std::invalid_argument for negative sizes
  /// and MemoryLimitError when the pixels would exceed the memory budget.
  Image(int width, int height, Rgb fill);

  [[nodiscard]] bool empty() const { return width <= 0 || height <= 0; }
  /// Precondition: 0 <= x < width, 0 <= y < height.
  [[nodiscard]] Rgb& at(int x, int y) { return pixels[index(x, y)]; }
  [[nodiscard]] const Rgb& at(int x, int y) const { return pixels[index(x, y)]; }
  [[nodiscard]] bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  [[nodiscard]] std::uint8_t* bytes() { return reinterpret_cast<std::uint8_t*>(pixels.data()); }
  [[nodiscard]] const std::uint8_t* bytes() const { return reinterpret_cast<const std::uint8_t*>(pixels.data()); }
  /// Number of pixels equal to c.
  [[nodiscard]] std::size_t count(Rgb c) const;

 private:
  [[nodiscard]] std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(width) * static_cast<std::size_t>(y);
  }
};

/// An 8-bit grey image, row-major, row 0 at the top (as image files store it): pixel (col, row)
/// is pixels[col + width * row].
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height values

  GreyImage() = default;
  /// A w x h image filled with `fill`. Throws std::invalid_argument for negative sizes and
  /// MemoryLimitError when the size overflows.
  GreyImage(int w, int h, std::uint8_t fill = 255);
  [[nodiscard]] std::uint8_t at(int col, int row) const {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)];
  }
  [[nodiscard]] std::uint8_t& at(int col, int row) {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)];
  }
  [[nodiscard]] bool empty() const { return pixels.empty(); }
};

}  // namespace voxnav
