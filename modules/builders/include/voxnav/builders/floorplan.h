#pragma once
/// \file floorplan.h
/// \brief Voxel models from floor plan images (the paper's Arboretum Professional Centre case).
///
/// A plan is a JSON config (format and example in docs/floorplans.md) naming, per storey, a
/// *walls* image (dark = wall) and, per slab, a *slab* image (black = slab, white = nothing, a grey
/// level = a stair step standing on the slab, its height given by the config's `steps` map), the
/// image scale, a downscale factor (image pixels per voxel), slab elevations and thicknesses and
/// wall heights. The builder turns them into a VoxelModel (0 air, 1 hard).
///
/// Pixel-to-voxel rules (d = downscale, s = d / pixelsPerMetre = the voxel size):
///  - image column -> +x; image row 0 is the north edge (largest y): voxel (x, y) covers the pixels
///    with columns [x d, (x+1) d) and rows [rows - (y+1) d, rows - y d), clipped to the image;
///  - a voxel column is *wall* when ANY of its pixels is wall (a 1-pixel wall stays one voxel);
///  - a voxel column is *slab* when MORE THAN HALF of its pixels are black or a step grey; its
///    step height is the most frequent height among those pixels (black = 0; ties: the higher);
///  - z: voxel 0 starts at the lowest slab bottom (elevation - thickness); a height h (m) becomes
///    the voxel boundary round((h - zBottom) / s); a slab fills [bottom, top), a step fills up to
///    its top, a wall fills from its slab's bottom to slab top + height.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/builders/readers.h>
#include <voxnav/core/grid_geometry.h>
#include <voxnav/core/image.h>
#include <voxnav/core/operator.h>
#include <voxnav/core/voxel_class.h>

namespace voxnav {

/// One slab: a concrete floor, with the stair steps that stand on it.
struct FloorplanSlab {
  std::string image;                 ///< resolved path (black slab, white nothing, grey steps)
  double elevation = 0.0;            ///< m: the slab's top
  double thickness = 0.0;            ///< m (> 0): the slab extends this far below its top
  std::map<int, double> steps;       ///< grey level (1..254) -> step top above the slab top (m, > 0)
};

/// One storey: walls standing on a slab.
struct FloorplanStorey {
  std::string walls;   ///< resolved path of the walls image (dark, < 128, = wall)
  int slab = 0;        ///< index into FloorplanConfig::slabs
  double height = 0.0; ///< m (> 0): wall top above the slab's top
};

/// A parsed and validated config (paths resolved relative to the config file).
struct FloorplanConfig {
  std::string file;                  ///< the config file (messages name it); "<config>" when built in code
  std::string name;                  ///< optional name of the plan
  double pixelsPerMetre = 0.0;       ///< image scale (> 0); from pixels_per_metre or pixels_per_foot / 0.3048
  int downscale = 1;                 ///< image pixels per voxel along x and y (>= 1)
  Eigen::Vector2d origin{0.0, 0.0};  ///< world x, y (m) of the images' left-bottom corner
  std::vector<FloorplanSlab> slabs;  ///< bottom to top (order not required)
  std::vector<FloorplanStorey> storeys;
  std::optional<int> roofSlab;       ///< the slab that is the roof (informational; it is built like any slab)

  /// The voxel size (m): downscale / pixelsPerMetre.
  [[nodiscard]] double voxelSize() const { return static_cast<double>(downscale) / pixelsPerMetre; }
  /// Every image the config names, slabs first, then storeys' walls, in order.
  [[nodiscard]] std::vector<std::string> imageFiles() const;
  /// Throws InputError(file, "key.path: message") when a value is out of range (the checks
  /// readFloorplanConfig makes; call it after editing a config in code).
  void validate() const;
};

/// Parses a config text. Paths in it are resolved relative to the directory of `file`.
/// Throws InputError(file, "key.path: message"), e.g. "office.json: slabs[2].thickness: expected a
/// positive number", for syntax errors, missing or mistyped keys and out-of-range values.
/// \param[in] text the JSON text; \param[in] file its name (messages; base of relative paths).
[[nodiscard]] FloorplanConfig parseFloorplanConfig(const std::string& text, const std::string& file);
/// Reads the config file `path` through `reader` (e.g. io::tryReadTextFile) and parses it;
/// InputError("PATH: cannot open the floor plan config") when it cannot be read,
/// std::invalid_argument when `reader` is empty.
[[nodiscard]] FloorplanConfig readFloorplanConfig(const std::string& path, const TextReader& reader);

/// Supplies the image of a path named by the config (readers.h). io::readGreyImage reads files;
/// tests and generators can serve images from memory.
using FloorplanImageReader = GreyImageReader;

/// What a build found and how long it took.
struct FloorplanBuildReport {
  int imageWidth = 0, imageHeight = 0;           ///< pixels
  std::size_t wallColumns = 0;                   ///< voxel columns that are wall in some storey (summed over storeys)
  std::size_t slabColumns = 0;                   ///< voxel columns that are slab (summed over slabs)
  std::size_t stepColumns = 0;                   ///< slab columns carrying a step (summed over slabs)
  std::size_t hardVoxels = 0;
  double secondsRead = 0.0;                      ///< reading and decoding the images
  double secondsBuild = 0.0;                     ///< reducing them and filling the grid
};

/// Builds the model. The grid: dims (ceil(cols/d), ceil(rows/d), top), origin (origin.x, origin.y,
/// lowest slab bottom), voxel size config.voxelSize(); `top` is the highest slab top, step top or
/// wall top. Images are read one at a time (memory: the model plus one image).
/// Throws InputError naming the file for unreadable images, images of different sizes (naming
/// both files and sizes) and slab pixels of a grey level the config does not map (naming the
/// level, the file and one pixel as column,row); MemoryLimitError when the grid would not fit.
/// \param[in]  config  a validated config.
/// \param[in]  reader  how images are read (io::readGreyImage: from disk); std::invalid_argument
///                     when empty.
/// \param[out] report  when not null, counts and timings.
[[nodiscard]] VoxelModel buildFloorplanModel(const FloorplanConfig& config, const FloorplanImageReader& reader,
                                             FloorplanBuildReport* report = nullptr);

/// The operator form (core/operator.h): set the config (or its file and a text reader) and the
/// image reader, optionally override the downscale, compute the model (buildFloorplanModel() does
/// the work).
class FloorplanBuilder : public Operator {
 public:
  using Ptr = std::shared_ptr<FloorplanBuilder>;
  using ConstPtr = std::shared_ptr<const FloorplanBuilder>;

  /// Reads the config at compute() time through `reader` (e.g. io::tryReadTextFile).
  void setInputFile(const std::string& path, TextReader reader);
  /// Uses a config given in code (validated at compute()).
  void setConfig(const FloorplanConfig& config);
  /// Overrides the config's downscale (>= 1, checked by validate()).
  void setDownscale(int downscale) { downscale_ = downscale; }
  /// How the config's images are read (io::readGreyImage: from the files). Required.
  void setImageReader(FloorplanImageReader reader) { reader_ = std::move(reader); }
  /// Checks that a config, its text reader and an image reader were set (std::logic_error naming
  /// the class), that a file's path is not empty ('path') and the downscale ('downscale' >= 1;
  /// std::invalid_argument naming the class and the parameter). compute() calls it.
  void validate() const;
  /// Validates, then builds the model; `model` is overwritten. InputError for bad configs or
  /// images; MemoryLimitError when the grid would not fit.
  void compute(VoxelModel& model);
  /// The config of the last compute() (with the overridden downscale).
  [[nodiscard]] const FloorplanConfig& config() const { return config_; }
  [[nodiscard]] const FloorplanBuildReport& report() const { return report_; }
  [[nodiscard]] const char* className() const override { return "FloorplanBuilder"; }

 private:
  std::string path_;
  TextReader textReader_;
  bool haveConfig_ = false;
  bool haveFile_ = false;
  FloorplanConfig config_;
  std::optional<int> downscale_;
  FloorplanImageReader reader_;
  FloorplanBuildReport report_;
};

}  // namespace voxnav
