/// \file floorplan_image.cpp
/// \brief Plan images in and out through OpenCV (the only builders TUs that include it are this
///        one and wall_extraction.cpp).
///
/// Any image OpenCV decodes becomes 8-bit grey: alpha composited onto white first (a transparent
/// background is paper, not ink), then luminance with integer weights 299/587/114 per mille, which
/// sum to 1000 so a neutral grey (g, g, g) keeps exactly its level g (the slab images' step levels
/// must survive this exactly). 16-bit images are reduced by rounding v / 257. Cost: linear in pixels.

#include <voxnav/builders/floorplan.h>

#include <filesystem>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>

namespace voxnav {
namespace {

inline unsigned over(unsigned c, unsigned a) { return (c * a + 255u * (255u - a) + 127u) / 255u; }
inline std::uint8_t luminance(unsigned r, unsigned g, unsigned b) {
  return static_cast<std::uint8_t>((299u * r + 587u * g + 114u * b + 500u) / 1000u);
}

}  // namespace

GreyImage readGreyImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "cannot open the image: no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "cannot read the image: it is a directory");
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(path, std::string("cannot read the image: ") + e.what());
  }
  if (m.empty()) throw InputError(path, "cannot read the image (not an image format OpenCV reads, or damaged)");
  if (m.dims != 2) throw InputError(path, "not a 2D image");
  if (m.depth() == CV_16U) {
    m.convertTo(m, CV_8U, 1.0 / 257.0);
  } else if (m.depth() != CV_8U) {
    cv::Mat n;
    cv::normalize(m, n, 0, 255, cv::NORM_MINMAX, CV_8U);  // float TIFFs and the like: stretch
    m = n;
  }
  requireMemory(checkedBytes(static_cast<std::size_t>(m.cols), static_cast<std::size_t>(m.rows), "image"),
                "the grey copy of " + path);
  GreyImage out(m.cols, m.rows);
  const int ch = m.channels();
  for (int r = 0; r < m.rows; ++r) {
    const std::uint8_t* p = m.ptr<std::uint8_t>(r);
    std::uint8_t* q = out.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(m.cols);
    for (int c = 0; c < m.cols; ++c, p += ch) {
      switch (ch) {
        case 1: q[c] = p[0]; break;
        case 2: q[c] = static_cast<std::uint8_t>(over(p[0], p[1])); break;
        case 3: q[c] = luminance(p[2], p[1], p[0]); break;  // OpenCV stores BGR
        default: {
          const unsigned a = p[3];
          q[c] = luminance(over(p[2], a), over(p[1], a), over(p[0], a));
        }
      }
    }
  }
  return out;
}

void writeGreyImage(const std::string& path, const GreyImage& image) {
  if (image.width <= 0 || image.height <= 0) throw std::invalid_argument("writeGreyImage: empty image for " + path);
  const cv::Mat m(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  bool ok = false;
  try {
    ok = cv::imwrite(path, m);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write " + path + ": " + e.what());
  }
  if (!ok) throw std::runtime_error("cannot write " + path);
}

}  // namespace voxnav
