#pragma once
/// \file office_plans.h
/// \brief The three-storey office building of datasets/office/: its floor plan images, drawn by
///        this program, and the facts the demo, the tests and the README use.
///
/// The building stands in for the paper's Arboretum Professional Centre (section "reconstruction
/// from floorplans", Figs. 7-10): three walls images (ground, second, third floor) and four slab
/// images (ground slab, two floor slabs, roof), the ground and second slabs with a stairway drawn
/// as grey steps, an elevator shaft left out as a hole in every slab. The scale is the paper's:
/// 20 pixels per foot (1.524 cm pixels), reduced 3 times to 4.572 cm voxels; the images are
/// 1557 x 2022 pixels, the model 519 x 674 x 196 voxels. datasets/office/README.md describes it.
///
/// Everything is laid out in metres in the world frame (x east, y north, z up; image row 0 is the
/// north edge) and snapped to the voxel grid (multiples of 3 pixels), so every wall, door and
/// tread covers whole voxels and the README's coordinates are exact.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace voxnav::office {

inline constexpr double kPixelsPerFoot = 20.0;                 ///< the paper's scale
inline constexpr int kDownscale = 3;                           ///< image pixels per voxel
inline constexpr double kPixelSize = 0.3048 / kPixelsPerFoot;  ///< m (1.524 cm)
inline constexpr double kVoxelSize = kPixelSize * kDownscale;  ///< m (4.572 cm)
inline constexpr int kWidthPx = 1557;                          ///< 519 voxels, 23.73 m (x)
inline constexpr int kHeightPx = 2022;                         ///< 674 voxels, 30.82 m (y)
inline constexpr const char* kConfigFile = "office.json";

/// An 8-bit grey image, row-major, row 0 at the top (the north edge).
struct PlanImage {
  std::string file;  ///< file name inside the dataset directory, e.g. "walls_ground.png"
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height values

  [[nodiscard]] std::uint8_t at(int col, int row) const {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)];
  }
};

/// The dataset: seven images (slabs first, bottom to top, then the walls of each storey) and the
/// text of office.json (the floor plan config of docs/floorplans.md).
struct OfficePlans {
  std::vector<PlanImage> images;
  std::string config;
};

/// Draws the images and writes the config text. Deterministic: the same bytes every call.
[[nodiscard]] OfficePlans drawOfficePlans();

/// Writes the images (8-bit grey PNG, zlib level 9) and office.json into `dir` (created when
/// missing), through io's atomic writers (io/image_file.h, io/text_file.h). Returns the file names written, config last.
/// Throws std::runtime_error naming the file when one cannot be written.
/// \param[in] dir the output directory.
std::vector<std::string> writeOfficePlans(const std::string& dir);

/// Reads an 8-bit grey PNG written by writeOfficePlans() (io::readGreyImage: any image, as grey).
/// Throws InputError naming the file when it cannot be read.
[[nodiscard]] PlanImage readPlanImage(const std::string& path);

/// An axis-aligned rectangle in world metres (x east, y north), [x0, x1) x [y0, y1).
struct Box2 {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  [[nodiscard]] bool contains(double x, double y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

/// One straight flight of stairs.
struct Stair {
  std::string name;    ///< "stair A"
  int fromStorey = 0;  ///< climbs from this storey's floor to the next one's
  Box2 run;            ///< the treads (m)
  bool climbsNorth = true;
  int risers = 16;       ///< the last riser ends on the upper floor
  double riser = 0.18;   ///< m (the config's step heights; the builder rounds each to the voxel grid)
  double tread = 0.0;    ///< m (whole voxels)
  double width = 0.0;    ///< m
};

struct Storey {
  std::string name;    ///< "ground floor", "second floor", "third floor"
  double floorZ = 0;   ///< top of the floor slab (m)
  double ceilingZ = 0; ///< bottom of the slab above (m)
};

struct Exit {
  std::string name;
  std::array<double, 3> point{};  ///< world (m): on the floor, at the centre of the door's middle voxel column
  Box2 door;                      ///< the gap in the outer wall
};

/// What the building is: heights, exits, stairs, the elevator hole (all world metres).
struct OfficeFacts {
  std::vector<Storey> storeys;  ///< ground, second, third
  double slabThickness = 0;
  double roofTop = 0;           ///< the top of the grid
  Box2 footprint;               ///< outer faces of the outer walls
  Box2 elevatorHole;            ///< the shaft: a hole in every slab
  std::vector<Stair> stairs;    ///< A: ground -> second, B: second -> third
  Exit mainEntrance;
  Exit emergencyExit;
};

/// The facts of the drawn building (snapped to the voxel grid, as drawn).
[[nodiscard]] const OfficeFacts& officeFacts();

}  // namespace voxnav::office
