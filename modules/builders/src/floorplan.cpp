/// \file floorplan.cpp
/// \brief Voxel models from floor plan images: the paper's "reconstruction from floorplans".
///
/// What: the Arboretum Professional Centre of the paper was rebuilt from edited floor plans: per
/// storey an image keeping only the walls, per slab an image with the slab as a black polygon and
/// the stair steps standing on it flood-filled in grey levels, one level per step height; a "little
/// piece of software" turned them into a 519 x 674 x 196 model at 4.55 cm (20 px per foot, reduced
/// by 3). This file is that software, with the rules written down (floorplan.h, docs/floorplans.md).
///
/// How: the first image fixes the grid (ceil(cols/d) x ceil(rows/d) columns; image row 0 is the
/// north edge, so rows are flipped into +y); the config alone fixes the heights (z = 0 at the lowest
/// slab bottom; every height is rounded to the nearest voxel boundary). Each image is then read,
/// checked (size; slab grey levels all mapped, else an error naming a pixel) and reduced to one
/// value per voxel column: for walls "any of the d x d pixels is dark" (a wall one pixel thick
/// stays one voxel thick however far the image is reduced), for slabs "more than half the pixels
/// are slab or step", with the most frequent step height among them (a majority vote keeps the
/// outline of holes where it is, instead of shrinking the elevator shaft by a voxel per side).
/// The column values become vertical runs, written slice by slice (z outermost, x fastest) so the
/// grid is filled in memory order. Walls start at their slab's bottom, so they also close the
/// slab thickness around holes (the shaft walls of consecutive storeys meet).
///
/// Cost: reading is the image decoders' (linear in pixels); the reduction touches every pixel once,
/// O(rows * cols) per image; the fill is O(nx * ny * nz) byte writes at most. Memory: the model,
/// one image (1 byte per pixel) and one int per voxel column; images are read one at a time.
///
/// Reference: B. Gorte, S. Zlatanova, F. Fadli, "Navigation in indoor voxel models", section
/// "Arboretum Professional Centre, reconstruction from floorplans".

#include <voxnav/builders/floorplan.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>

namespace voxnav {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string sizeText(const GreyImage& im) { return std::to_string(im.width) + " x " + std::to_string(im.height) + " pixels"; }

/// Heights in voxels: z index of the voxel boundary nearest to world height h (m).
struct Heights {
  double bottom = 0.0;  ///< world z (m) of the grid's bottom face
  double voxel = 1.0;
  /// Voxels from the bottom to height h (m), in double (checked by checkedGridDims before use as int).
  [[nodiscard]] double count(double h) const { return std::floor((h - bottom) / voxel + 0.5 + 1e-9); }
  [[nodiscard]] int at(double h) const { return static_cast<int>(count(h)); }
};

/// The voxel column rectangle of pixels: columns [c0, c1), rows [r0, r1).
struct PixelBlock {
  int c0, c1, r0, r1;
};
PixelBlock blockOf(int x, int y, int d, int width, int height) {
  PixelBlock b{};
  b.c0 = x * d;
  b.c1 = std::min(width, (x + 1) * d);
  b.r1 = height - y * d;
  b.r0 = std::max(0, height - (y + 1) * d);
  return b;
}

/// Writes value 1 into [zFrom, zTo[col]) for every column whose zTo[col] > zFrom, slice by slice.
void fillRuns(VoxelModel& model, int zFrom, const std::vector<int>& zTo) {
  const Eigen::Vector3i dims = model.dims();
  const std::size_t columns = static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y());
  int zMax = zFrom;
  for (const int t : zTo) zMax = std::max(zMax, t);
  zFrom = std::max(0, zFrom);
  zMax = std::min(zMax, dims.z());
  for (int z = zFrom; z < zMax; ++z) {
    std::uint8_t* slice = model.data() + columns * static_cast<std::size_t>(z);
    for (std::size_t c = 0; c < columns; ++c) {
      if (zTo[c] > z) slice[c] = kHard;
    }
  }
}

}  // namespace

VoxelModel buildFloorplanModel(const FloorplanConfig& config, const FloorplanImageReader& reader,
                               FloorplanBuildReport* reportOut) {
  if (!reader) throw std::invalid_argument("buildFloorplanModel: no image reader (io::readGreyImage reads files)");
  config.validate();
  FloorplanBuildReport report;
  const int d = config.downscale;
  const double s = config.voxelSize();

  // Heights from the config alone.
  Heights hz;
  hz.voxel = s;
  hz.bottom = std::numeric_limits<double>::infinity();
  for (const auto& slab : config.slabs) hz.bottom = std::min(hz.bottom, slab.elevation - slab.thickness);
  double nzCount = 1.0;  // in double until checkedGridDims: an elevation of 1e12 m must not wrap an int
  for (const auto& slab : config.slabs) {
    double highest = slab.elevation;
    for (const auto& [level, h] : slab.steps) highest = std::max(highest, slab.elevation + h);
    nzCount = std::max(nzCount, hz.count(highest));
  }
  for (const auto& st : config.storeys) {
    nzCount = std::max(nzCount, hz.count(config.slabs[static_cast<std::size_t>(st.slab)].elevation + st.height));
  }

  // The first image fixes the grid; the others must match it.
  const auto t0 = std::chrono::steady_clock::now();
  const std::string& firstFile = config.slabs.front().image;
  GreyImage image = reader(firstFile);
  report.secondsRead += secondsSince(t0);
  const int width = image.width, height = image.height;
  if (width <= 0 || height <= 0) throw InputError(firstFile, "the image is empty");
  report.imageWidth = width;
  report.imageHeight = height;
  const int nx = (width + d - 1) / d, ny = (height + d - 1) / d;
  const int nz = checkedGridDims({static_cast<double>(nx), static_cast<double>(ny), nzCount},
                                 "a floor plan model at " + std::to_string(s) + " m (from " + firstFile + ")")
                     .z();
  const GridGeometry geometry({nx, ny, nz}, {config.origin.x(), config.origin.y(), hz.bottom}, s);
  const std::size_t columns = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  requireMemory(checkedBytes(geometry.voxelCount(), 1, "floor plan model") + checkedBytes(columns, sizeof(int), "floor plan columns"),
                "a floor plan model of " + geometry.describe());
  VoxelModel model(geometry, kAir);
  std::vector<int> zTo(columns);

  auto load = [&](const std::string& file, bool first) {
    if (!first) {
      const auto t = std::chrono::steady_clock::now();
      image = reader(file);
      report.secondsRead += secondsSince(t);
    }
    if (image.width != width || image.height != height) {
      throw InputError(file, "is " + sizeText(image) + " but " + firstFile + " is " + std::to_string(width) + " x " +
                                 std::to_string(height) + " pixels; all images of a plan must have the same size");
    }
  };

  const auto tb = std::chrono::steady_clock::now();
  double readDuringBuild = 0.0;
  for (std::size_t si = 0; si < config.slabs.size(); ++si) {
    const FloorplanSlab& slab = config.slabs[si];
    const double r0 = report.secondsRead;
    load(slab.image, si == 0);
    readDuringBuild += report.secondsRead - r0;

    // Level -> index into the distinct heights (0 = the slab itself), -1 = nothing, -2 = unmapped.
    std::vector<double> heightsM{0.0};
    for (const auto& [level, h] : slab.steps) heightsM.push_back(h);
    std::sort(heightsM.begin(), heightsM.end());
    heightsM.erase(std::unique(heightsM.begin(), heightsM.end()), heightsM.end());
    std::array<int, 256> lut{};
    lut.fill(-2);
    lut[255] = -1;
    lut[0] = 0;
    for (const auto& [level, h] : slab.steps) {
      lut[static_cast<std::size_t>(level)] =
          static_cast<int>(std::lower_bound(heightsM.begin(), heightsM.end(), h) - heightsM.begin());
    }
    // One pass to refuse unmapped levels, naming the first such pixel in raster order.
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
      const std::uint8_t v = image.pixels[i];
      if (lut[v] != -2) continue;
      const std::size_t n = static_cast<std::size_t>(std::count(image.pixels.begin(), image.pixels.end(), v));
      std::string mapped;
      for (const auto& [level, h] : slab.steps) mapped += (mapped.empty() ? "" : ", ") + std::to_string(level);
      throw InputError(slab.image,
                       "grey level " + std::to_string(v) + " at pixel (column " + std::to_string(i % static_cast<std::size_t>(width)) +
                           ", row " + std::to_string(i / static_cast<std::size_t>(width)) + ") is not mapped by slabs[" +
                           std::to_string(si) + "].steps in " + config.file + " (" + std::to_string(n) +
                           " pixels have it; mapped levels: " + (mapped.empty() ? "none" : mapped) +
                           "; 0 is the slab, 255 is nothing)");
    }
    std::vector<int> stepTop(heightsM.size());
    for (std::size_t k = 0; k < heightsM.size(); ++k) stepTop[k] = hz.at(slab.elevation + heightsM[k]);
    const int zBottom = hz.at(slab.elevation - slab.thickness);

    std::vector<int> counts(heightsM.size());
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const PixelBlock b = blockOf(x, y, d, width, height);
        std::fill(counts.begin(), counts.end(), 0);
        int solid = 0;
        for (int r = b.r0; r < b.r1; ++r) {
          const std::uint8_t* row = image.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(width);
          for (int c = b.c0; c < b.c1; ++c) {
            const int k = lut[row[c]];
            if (k >= 0) {
              ++counts[static_cast<std::size_t>(k)];
              ++solid;
            }
          }
        }
        const int total = (b.r1 - b.r0) * (b.c1 - b.c0);
        int top = zBottom;  // nothing
        if (2 * solid > total) {
          std::size_t best = 0;
          for (std::size_t k = 1; k < counts.size(); ++k) {
            if (counts[k] >= counts[best]) best = k;  // ties: the higher step (heights ascend)
          }
          top = stepTop[best];
          ++report.slabColumns;
          if (best > 0) ++report.stepColumns;
        }
        zTo[static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(y)] = top;
      }
    }
    fillRuns(model, zBottom, zTo);
  }

  for (std::size_t si = 0; si < config.storeys.size(); ++si) {
    const FloorplanStorey& st = config.storeys[si];
    const FloorplanSlab& slab = config.slabs[static_cast<std::size_t>(st.slab)];
    const double r0 = report.secondsRead;
    load(st.walls, false);
    readDuringBuild += report.secondsRead - r0;
    const int zBottom = hz.at(slab.elevation - slab.thickness);
    const int top = hz.at(slab.elevation + st.height);
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const PixelBlock b = blockOf(x, y, d, width, height);
        bool wall = false;
        for (int r = b.r0; r < b.r1 && !wall; ++r) {
          const std::uint8_t* row = image.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(width);
          for (int c = b.c0; c < b.c1; ++c) {
            if (row[c] < 128) {
              wall = true;
              break;
            }
          }
        }
        zTo[static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(y)] = wall ? top : zBottom;
        if (wall) ++report.wallColumns;
      }
    }
    fillRuns(model, zBottom, zTo);
  }
  report.secondsBuild = secondsSince(tb) - readDuringBuild;
  report.hardVoxels = model.count(kHard);
  if (reportOut) *reportOut = report;
  return model;
}

void FloorplanBuilder::setInputFile(const std::string& path, TextReader reader) {
  path_ = path;
  textReader_ = std::move(reader);
  haveConfig_ = false;
  haveFile_ = true;
}

void FloorplanBuilder::setConfig(const FloorplanConfig& config) {
  config_ = config;
  haveConfig_ = true;
  haveFile_ = false;
  path_.clear();
}

void FloorplanBuilder::validate() const {
  if (!haveConfig_ && !haveFile_) fail("no config; call setInputFile() or setConfig() first");
  if (haveFile_ && path_.empty()) badParameter("path", "(of setInputFile) is empty: give the config file");
  if (!reader_) fail("no image reader; call setImageReader() first (io::readGreyImage reads files)");
  if (haveFile_ && !textReader_) fail("no reader for " + path_ + "; pass one to setInputFile() (io::tryReadTextFile reads files)");
  if (downscale_ && *downscale_ < 1) badParameter("downscale", "must be >= 1 image pixels per voxel, got " + std::to_string(*downscale_));
}

void FloorplanBuilder::compute(VoxelModel& model) {
  validate();
  if (!haveConfig_) config_ = readFloorplanConfig(path_, textReader_);
  if (downscale_) config_.downscale = *downscale_;
  model = buildFloorplanModel(config_, reader_, &report_);
}

}  // namespace voxnav
