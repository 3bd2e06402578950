#pragma once
/// \file wall_extraction.h
/// \brief Walls images from CAD floor plan drawings, and their evaluation against ground truth.
///
/// The paper edited its plans by hand to keep "basically only the walls". extractWalls() does that
/// edit for CAD drawings, by colour and stroke thickness:
///  1. *ink*: pixels (alpha composited onto white) that read as one of the wall `colours` covering
///     at least `minCoverage` of the pixel (anti-aliased and semi-transparent strokes are ink mixed
///     with white paper: p = a c + (1 - a) white; the coverage a is the projection of p - white on
///     c - white, and p must lie within `colourTolerance`, an RGB distance, of that line), or darker
///     than `darkThreshold` when no colour is given;
///  2. *reduce* (optional): blocks of `reduce` x `reduce` pixels become one pixel, set when ANY of
///     its pixels is ink (thin lines survive the reduction; the scale becomes S / reduce);
///  3. *close* (optional): morphological closing with a disc of diameter `closeGap` (m), bridging
///     small breaks in the strokes;
///  4. *fill outlined walls* (optional): CAD draws walls as two parallel outlines; a background
///     pocket enclosed by ink (not touching the image border) whose inscribed width is at most
///     `maxWallThickness` (m) is filled. Rooms are wider and stay empty;
///  5. *open*: morphological opening with a disc of diameter `minWallThickness` (m): a stroke
///     survives only where a disc that wide fits inside it, so text, dimension lines, hatching and
///     furniture outlines (thin) disappear and walls (thick, or filled in step 4) remain;
///  6. *drop specks* (optional): 8-connected wall pieces smaller than `minArea` (m^2) are removed
///     (symbols such as pipes and columns drawn as small closed outlines in the wall colour).
/// Closing and opening are exact Euclidean disc operations computed with distance transforms
/// (cost independent of the disc size): a disc of diameter D pixels is {v : |v| <= (D - 1) / 2},
/// so a straight stroke of width >= D pixels survives the opening and one of width < D - 1 does not.
/// The result is a walls image in the floor plan convention: 0 (black) wall, 255 (white) not.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/builders/floorplan.h>
#include <voxnav/builders/readers.h>
#include <voxnav/core/image.h>

namespace voxnav {

/// "#00ff00", "00FF00" or a name (black, red, green, blue, cyan, magenta, yellow) -> RGB;
/// std::invalid_argument otherwise.
[[nodiscard]] Rgb parseColour(const std::string& text);

struct WallExtractionOptions {
  std::vector<Rgb> colours;        ///< wall ink colours; empty: dark pixels are ink
  double colourTolerance = 60.0;   ///< RGB distance (0..441) from the line between a wall colour and white
  double minCoverage = 0.5;        ///< fraction (0..1] of a pixel a wall colour must cover
  int darkThreshold = 128;         ///< with no colours: luminance below this is ink
  int reduce = 1;                  ///< pixels per output pixel (>= 1), ANY rule
  double closeGap = 0.0;           ///< m: closing disc diameter (0: no closing)
  double maxWallThickness = 0.0;   ///< m: fill enclosed pockets up to this width (0: no filling)
  double minWallThickness = 0.10;  ///< m: opening disc diameter (0: no opening)
  double minArea = 0.0;            ///< m^2: smaller wall pieces are dropped (0: keep all)
};

struct WallExtractionReport {
  int width = 0, height = 0;        ///< of the output (pixels)
  double pixelsPerMetre = 0.0;      ///< of the output (input scale / reduce)
  std::size_t inkPixels = 0;        ///< ink after the reduction
  std::size_t filledPixels = 0;     ///< added by filling outlined walls
  std::size_t wallPixels = 0;       ///< in the result
  double secondsInk = 0.0, secondsMorphology = 0.0;
};

/// Extracts the walls of a plan drawing (steps in the file comment).
/// \param[in]  image          the drawing, RGB with alpha already composited onto white (as
///                            io::readImage decodes it).
/// \param[in]  pixelsPerMetre its scale (> 0).
/// \param[in]  options        colours, thicknesses (m), reduction.
/// \param[out] report         when not null: sizes, counts, timings.
/// \return the walls image (0 wall, 255 not), ceil(width / reduce) x ceil(height / reduce).
/// Throws std::invalid_argument naming extractWalls for bad options, MemoryLimitError when the
/// working images (about 9 bytes per output pixel) would not fit.
[[nodiscard]] GreyImage extractWalls(const Image& image, double pixelsPerMetre, const WallExtractionOptions& options,
                                     WallExtractionReport* report = nullptr);

/// Polygons (world metres) filled into an image: 0 inside, 255 outside. Pixel centres: column c
/// and row r sample world (left + (c + 0.5) / S, top - (r + 0.5) / S), so image rows run south.
/// \param[in] polygons     closed outlines, any orientation.
/// \param[in] width,height of the image (pixels).
/// \param[in] pixelsPerMetre S.
/// \param[in] topLeft      world (x, y) of the image's top-left corner (m).
[[nodiscard]] GreyImage rasterizePolygons(const std::vector<std::vector<Eigen::Vector2d>>& polygons, int width, int height,
                                          double pixelsPerMetre, const Eigen::Vector2d& topLeft = Eigen::Vector2d::Zero());

/// Pixel agreement of two walls images (wall = value < 128 in both).
struct WallScore {
  std::size_t truePositive = 0;   ///< wall in both
  std::size_t falsePositive = 0;  ///< extracted, not in the truth
  std::size_t falseNegative = 0;  ///< in the truth, not extracted
  double iou = 0.0;               ///< TP / (TP + FP + FN)
  double precision = 0.0;         ///< TP / (TP + FP)
  double recall = 0.0;            ///< TP / (TP + FN)
};
/// Throws std::invalid_argument when the sizes differ.
[[nodiscard]] WallScore scoreWalls(const GreyImage& extracted, const GreyImage& truth);
/// A picture of the agreement: TP black (0, 0, 0), FP red (230, 0, 0), FN blue (0, 90, 230), rest
/// white. Throws std::invalid_argument when the sizes differ.
[[nodiscard]] Image wallOverlay(const GreyImage& extracted, const GreyImage& truth);

/// One floor of an MLStructFP plan (fp.json): the drawing, its scale and the ground truth, in the
/// dataset's frame (x east, y north, metres; the drawing's pixel (c, r) is world (c / S, -r / S)).
struct MlstructPlan {
  std::string image;                                 ///< resolved path of the drawing
  double pixelsPerMetre = 0.0;                       ///< S
  std::vector<std::vector<Eigen::Vector2d>> walls;   ///< wall rectangles (4 corners each)
  std::vector<std::vector<Eigen::Vector2d>> slabs;   ///< slab outlines
};
/// Reads the first floor of an MLStructFP JSON file (its rects and slabs of that floor) through
/// `reader` (e.g. io::tryReadTextFile). InputError naming the file when it cannot be read, and the
/// key for missing or mistyped values; std::invalid_argument when `reader` is empty.
[[nodiscard]] MlstructPlan readMlstructPlan(const std::string& path, const TextReader& reader);

}  // namespace voxnav
