#pragma once
// A binary PGM written by hand, so that the image readers are tested on a file no voxnav code
// wrote (OpenCV reads PGM like any other format).

#include <fstream>
#include <string>

namespace voxnav::test {

/// Writes a w x h 8-bit PGM whose pixel (col, row) is value(col, row).
template <typename F>
void writePgm(const std::string& path, int w, int h, F&& value) {
  std::ofstream f(path, std::ios::binary);
  f << "P5\n" << w << " " << h << "\n255\n";
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) f.put(static_cast<char>(value(c, r)));
  }
}

}  // namespace voxnav::test
