// Image files through OpenCV's codecs: the only translation unit of voxnav's modules that uses
// opencv2/imgcodecs.hpp (with the plugin that implements it).
//
// Reading: decodeImage() is the single reader (existence, directory, decoding, each an InputError
// naming the file); the typed readers convert its cv::Mat (any depth and channel count as stored)
// to our value types. Alpha is composited onto white with over(c, a) = (c a + 255 (255 - a) + 127)
// / 255, luminance uses integer weights 299/587/114 per mille, which sum to 1000 so a neutral grey
// keeps exactly its level (the floor plans' step levels must survive this). OpenCV stores BGR.
//
// Writing: encodeImage() hands a cv::Mat to imwrite under the temporary name of writeAtomically,
// which keeps the real extension last (OpenCV picks the encoder from it) and removes the
// temporary when imwrite fails. Cost: linear in pixels, plus zlib for PNG.
//
// imread and imwrite are reached through the image codecs plugin (plugin/image_codecs.cpp says
// why), loaded once, on the first image read or written, from the first of: $VOXNAV_PLUGIN_DIR,
// the running program's folder and its ../lib/voxnav, the build tree's copy, the installed copy.
// This file only includes opencv2/imgcodecs.hpp for its flag constants; nothing links its library.

#include <voxnav/io/image_file.h>
#include <voxnav/sensor/range_image_check.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <dlfcn.h>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>
#include <voxnav/io/atomic_file.h>

namespace voxnav::io {
namespace {

/// The plugin's entry points (plugin/image_codecs.cpp).
struct Codecs {
  bool (*read)(const std::string& path, int flags, cv::Mat& out, std::string& error) = nullptr;
  bool (*write)(const std::string& path, const cv::Mat& image, const std::vector<int>& params, bool& written,
                std::string& error) = nullptr;
};

constexpr const char* kPluginFile = VOXNAV_IMAGE_CODECS_FILE;  // the plugin target's file name (CMake)

/// Where the plugin may be, in the order tried.
std::vector<std::string> pluginCandidates() {
  std::vector<std::string> out;
  if (const char* dir = std::getenv("VOXNAV_PLUGIN_DIR"); dir != nullptr && *dir != '\0') {
    out.push_back(std::string(dir) + "/" + kPluginFile);
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && exe.has_parent_path()) {
    out.push_back((exe.parent_path() / kPluginFile).string());
    out.push_back((exe.parent_path() / ".." / "lib" / "voxnav" / kPluginFile).string());
  }
  out.push_back(std::string(VOXNAV_IMAGE_CODECS_BUILD_DIR) + "/" + kPluginFile);
  out.push_back(std::string(VOXNAV_IMAGE_CODECS_INSTALL_DIR) + "/" + kPluginFile);
  return out;
}

Codecs loadCodecs() {
  std::string tried;
  for (const std::string& path : pluginCandidates()) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) continue;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      tried += "\n  " + path + ": " + (why != nullptr ? why : "dlopen failed");
      continue;
    }
    using Version = const char* (*)();
    const auto version = reinterpret_cast<Version>(dlsym(handle, "voxnav_image_codecs_opencv"));
    Codecs c;
    c.read = reinterpret_cast<decltype(c.read)>(dlsym(handle, "voxnav_image_read"));
    c.write = reinterpret_cast<decltype(c.write)>(dlsym(handle, "voxnav_image_write"));
    if (version == nullptr || c.read == nullptr || c.write == nullptr) {
      tried += "\n  " + path + ": not voxnav's image codecs plugin (missing entry points)";
      dlclose(handle);
      continue;
    }
    if (std::string(version()) != CV_VERSION) {
      tried += "\n  " + path + ": built with OpenCV " + version() + ", this program with " + CV_VERSION;
      dlclose(handle);
      continue;
    }
    return c;  // the handle stays open for the process
  }
  throw std::runtime_error(std::string("cannot load voxnav's image codecs (") + kPluginFile +
                           ", OpenCV imgcodecs)" + (tried.empty() ? std::string(": not found") : ":" + tried) +
                           "; set VOXNAV_PLUGIN_DIR to the folder that holds it");
}

/// The plugin, loaded on first use (thread-safe: a function-local static).
const Codecs& codecs() {
  static const Codecs c = loadCodecs();
  return c;
}

inline unsigned over(unsigned c, unsigned a) { return (c * a + 255u * (255u - a) + 127u) / 255u; }
inline std::uint8_t luminance(unsigned r, unsigned g, unsigned b) {
  return static_cast<std::uint8_t>((299u * r + 587u * g + 114u * b + 500u) / 1000u);
}

/// The one image reader: the file decoded unchanged (depth and channels as stored).
cv::Mat decodeImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "cannot open the image: no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "cannot read the image: it is a directory");
  cv::Mat m;
  std::string error;
  if (!codecs().read(path, cv::IMREAD_UNCHANGED, m, error)) throw InputError(path, "cannot read the image: " + error);
  if (m.empty() || m.dims != 2) throw InputError(path, "cannot read the image (not an image format OpenCV reads, or damaged)");
  return m;
}

/// The one image writer: `m` encoded by the extension of `path` with OpenCV's `params`, atomically.
void encodeImage(const std::string& path, const cv::Mat& m, const char* who, const std::vector<int>& params = {}) {
  writeAtomically(path, [&](const std::string& tmp) {
    bool ok = false;
    std::string error;
    if (!codecs().write(tmp, m, params, ok, error)) {
      throw std::runtime_error(std::string(who) + ": cannot write '" + path + "': " + error);
    }
    if (!ok) throw std::runtime_error(std::string(who) + ": cannot write '" + path + "'");
  });
}

}  // namespace

Image readImage(const std::string& path) {
  cv::Mat m = decodeImage(path);
  if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 257.0);
  if (m.depth() != CV_8U) throw InputError(path, "unsupported pixel type (expected 8 or 16 bits per channel)");
  Image out(m.cols, m.rows, Rgb{});
  const int ch = m.channels();
  for (int r = 0; r < m.rows; ++r) {
    const std::uint8_t* p = m.ptr<std::uint8_t>(r);
    for (int c = 0; c < m.cols; ++c, p += ch) {
      Rgb& q = out.at(c, r);
      switch (ch) {
        case 1: q = {p[0], p[0], p[0]}; break;
        case 2: {
          const auto v = static_cast<std::uint8_t>(over(p[0], p[1]));
          q = {v, v, v};
          break;
        }
        case 3: q = {p[2], p[1], p[0]}; break;
        default: {
          const unsigned a = p[3];
          q = {static_cast<std::uint8_t>(over(p[2], a)), static_cast<std::uint8_t>(over(p[1], a)),
               static_cast<std::uint8_t>(over(p[0], a))};
        }
      }
    }
  }
  return out;
}

GreyImage readGreyImage(const std::string& path) {
  cv::Mat m = decodeImage(path);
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
        case 3: q[c] = luminance(p[2], p[1], p[0]); break;
        default: {
          const unsigned a = p[3];
          q[c] = luminance(over(p[2], a), over(p[1], a), over(p[0], a));
        }
      }
    }
  }
  return out;
}

static std::vector<int> pngParams(const std::string& path, int compression) {
  if (compression < -1 || compression > 9) {
    throw std::invalid_argument("writePng: compression must lie in -1..9, got " + std::to_string(compression) + " for '" + path + "'");
  }
  if (compression < 0) return {};
  return {cv::IMWRITE_PNG_COMPRESSION, compression};
}

void writePng(const std::string& path, const Image& image, int compression) {
  if (image.empty() ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height)) {
    throw std::invalid_argument("writePng: empty or inconsistent image for '" + path + "'");
  }
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bytes()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  encodeImage(path, bgr, "writePng", pngParams(path, compression));
}

void writePng(const std::string& path, const GreyImage& image, int compression) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height)) {
    throw std::invalid_argument("writePng: empty or inconsistent image for '" + path + "'");
  }
  const cv::Mat m(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  encodeImage(path, m, "writePng", pngParams(path, compression));
}

void writeRangePng16(const std::string& path, const RangeImage& image) {
  requireConsistentRangeImage(image, "writeRangePng16");
  cv::Mat mm(image.rows, image.columns, CV_16UC1);
  for (int r = 0; r < image.rows; ++r) {
    auto* row = mm.ptr<std::uint16_t>(r);
    for (int c = 0; c < image.columns; ++c) {
      const float v = image.at(r, c);
      std::uint16_t q = 0;
      if (std::isfinite(v) && v > 0.0f) {
        const double m = std::round(static_cast<double>(v) * 1000.0);
        q = static_cast<std::uint16_t>(std::clamp(m, 1.0, 65535.0));  // a return never reads as "none"
      }
      row[c] = q;
    }
  }
  encodeImage(path, mm, "writeRangePng16");
}

RangeImage readRangePng16(const std::string& path) {
  const cv::Mat m = decodeImage(path);
  if (m.type() != CV_16UC1) {
    throw InputError(path, "not a 16-bit single-channel range image (" + std::to_string(m.channels()) + " channels, " +
                               std::to_string(m.elemSize1() * 8) + " bits)");
  }
  RangeImage out;
  out.rows = m.rows;
  out.columns = m.cols;
  out.range.resize(static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols));
  for (int r = 0; r < m.rows; ++r) {
    const auto* row = m.ptr<std::uint16_t>(r);
    for (int c = 0; c < m.cols; ++c) {
      out.range[static_cast<std::size_t>(r) * static_cast<std::size_t>(m.cols) + static_cast<std::size_t>(c)] =
          row[c] == 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(row[c]) / 1000.0f;
    }
  }
  return out;
}

void writeRangeTiff(const std::string& path, const RangeImage& image) {
  requireConsistentRangeImage(image, "writeRangeTiff");
  cv::Mat m(image.rows, image.columns, CV_32FC1);
  for (int r = 0; r < image.rows; ++r) {
    auto* row = m.ptr<float>(r);
    for (int c = 0; c < image.columns; ++c) row[c] = image.at(r, c);
  }
  encodeImage(path, m, "writeRangeTiff");
}

RangeImage readRangeTiff(const std::string& path) {
  const cv::Mat m = decodeImage(path);
  if (m.type() != CV_32FC1) throw InputError(path, "not a single-channel float32 range image");
  RangeImage out;
  out.rows = m.rows;
  out.columns = m.cols;
  out.range.resize(static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols));
  for (int r = 0; r < m.rows; ++r) {
    const auto* row = m.ptr<float>(r);
    std::copy(row, row + m.cols, out.range.begin() + static_cast<std::ptrdiff_t>(r) * m.cols);
  }
  return out;
}

}  // namespace voxnav::io
