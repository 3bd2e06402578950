// The image codecs plugin, libvoxnav_image_codecs.so: OpenCV's imread and imwrite behind C entry
// points, which io's image_file.cpp loads with dlopen on the first image read or written.
//
// Why a plugin: Debian's libopencv_imgcodecs is built with GDAL, and GDAL brings about 110 more
// shared libraries (poppler, HDF5, NetCDF, the PostgreSQL and MariaDB clients, ...). Linked into a
// program, the dynamic loader maps and relocates them all before main: a process that links them
// started in 0.29-0.34 s on this machine, one that does not in 0.15-0.16 s (the same libraries
// otherwise; docs/architecture.md). Every voxnav command and every one of the test suite's
// processes paid that, whether it touched an image or not. Loaded on first use, only the commands
// that read or write an image pay it, once. OpenCV's own video I/O backends are plugins for the
// same reason.
//
// The interface: plain functions with C names (no C++ name mangling to look up), C++ types as
// arguments, the same compiler and OpenCV on both sides; voxnav_image_codecs_opencv() returns the
// OpenCV version the plugin was built with, which the loader checks against its own.

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#define VOXNAV_PLUGIN_API extern "C" __attribute__((visibility("default")))

VOXNAV_PLUGIN_API const char* voxnav_image_codecs_opencv() { return CV_VERSION; }

/// cv::imread(path, flags) into `out`; false with `error` when OpenCV throws (an empty `out` with
/// true: OpenCV could not decode the file).
VOXNAV_PLUGIN_API bool voxnav_image_read(const std::string& path, int flags, cv::Mat& out, std::string& error) {
  try {
    out = cv::imread(path, flags);
    return true;
  } catch (const cv::Exception& e) {
    error = e.what();
    return false;
  }
}

/// cv::imwrite(path, image, params) into `written`; false with `error` when OpenCV throws.
VOXNAV_PLUGIN_API bool voxnav_image_write(const std::string& path, const cv::Mat& image, const std::vector<int>& params,
                                          bool& written, std::string& error) {
  try {
    written = cv::imwrite(path, image, params);
    return true;
  } catch (const cv::Exception& e) {
    error = e.what();
    return false;
  }
}
