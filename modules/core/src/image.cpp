// Image storage: the two picture types of core/image.h. File formats are io's (io/image_file.h).

#include <voxnav/core/image.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include <voxnav/core/memory.h>

namespace voxnav {

Image::Image(int w, int h, Rgb fill) : width(w), height(h) {
  if (w < 0 || h < 0) {
    throw std::invalid_argument("Image: negative size " + std::to_string(w) + " x " + std::to_string(h));
  }
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  requireMemory(checkedBytes(n, sizeof(Rgb), "Image"),
                "an image of " + std::to_string(w) + " x " + std::to_string(h) + " pixels");
  pixels.assign(n, fill);
}

std::size_t Image::count(Rgb c) const {
  return static_cast<std::size_t>(std::count(pixels.begin(), pixels.end(), c));
}

GreyImage::GreyImage(int w, int h, std::uint8_t fill) : width(w), height(h) {
  if (w < 0 || h < 0) throw std::invalid_argument("GreyImage: negative size");
  const std::size_t n = checkedBytes(static_cast<std::size_t>(w), static_cast<std::size_t>(h), "GreyImage");
  requireMemory(n, "a grey image of " + std::to_string(w) + " x " + std::to_string(h) + " pixels");
  pixels.assign(n, fill);
}

}  // namespace voxnav
