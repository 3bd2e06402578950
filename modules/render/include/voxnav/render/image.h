#pragma once
/// \file image.h
/// \brief An 8-bit RGB picture in memory, and writing it to a PNG file.
///
/// The renderers (oblique.h, plan.h) return an Image; writePng() stores it. OpenCV does the PNG
/// encoding inside the render module's .cpp files; no OpenCV type appears here.

#include <cstddef>
#include <cstdint>
#include <string>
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

/// Writes `image` as an 8-bit RGB PNG to `path`. The data go to a temporary file in the same
/// directory (its name also ends in ".png") that is then renamed onto `path`, so a failure never
/// leaves a partial file and a reader never sees one. Throws std::invalid_argument for an empty
/// or inconsistent image and std::runtime_error naming `path` when the file cannot be written
/// (missing directory, no permission, disk full).
void writePng(const std::string& path, const Image& image);

}  // namespace voxnav
