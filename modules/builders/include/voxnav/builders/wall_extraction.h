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
///     small breaks in the strokes; with kCloseMeasured the disc is measured from the ink: CAD
///     draws a wall as two outlines its thickness apart, often open at ends and doorways, so the
///     most frequent spacing of parallel strokes (the height of the background's distance ridges)
///     between the minimum and maximum wall thickness, plus two pixels, bridges each pair into a
///     solid wall while doorways (wider) stay open;
///  4. *fill outlined walls* (optional): CAD draws walls as two parallel outlines; a background
///     pocket enclosed by ink (not touching the image border) whose inscribed width is at most
///     `maxWallThickness` (m) is filled. Rooms are wider and stay empty;
///  5. *open*: morphological opening with a disc of diameter `minWallThickness` (m): a stroke
///     survives only where a disc that wide fits inside it, so text, dimension lines, hatching and
///     furniture outlines (thin) disappear and walls (thick, or filled in step 4) remain;
///  6. *drop specks* (optional): 8-connected wall pieces smaller than `minArea` (m^2) are removed
///     (symbols such as pipes and columns drawn as small closed outlines in the wall colour);
///  7. *no solid blocks* (optional, `wallLikeOnly`): a piece stays when it is at least three
///     times as long as thick (second moments' ratio >= 9) or open (covering at most 35 % of its
///     bounding box: walls meeting walls), however short: a stair's treads or hatching that the
///     closing merged into a block, a column, go; wall stubs stay.
/// Closing and opening are exact Euclidean disc operations computed with distance transforms
/// (cost independent of the disc size): a disc of diameter D pixels is {v : |v| <= (D - 1) / 2},
/// so a straight stroke of width >= D pixels survives the opening and one of width < D - 1 does not.
/// The result is a walls image in the floor plan convention: 0 (black) wall, 255 (white) not.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <voxnav/builders/floorplan.h>
#include <voxnav/builders/readers.h>
#include <voxnav/core/image.h>

namespace voxnav {

/// "#00ff00", "00FF00" or a name (black, red, green, blue, cyan, magenta, yellow) -> RGB;
/// std::invalid_argument otherwise.
[[nodiscard]] Rgb parseColour(const std::string& text);
/// "#rrggbb" (lower case), as parseColour reads it back.
[[nodiscard]] std::string formatColour(const Rgb& colour);

/// WallExtractionOptions::closeGap: measured from the drawing (the spacing of its outline pairs).
inline constexpr double kCloseMeasured = -1.0;

struct WallExtractionOptions {
  std::vector<Rgb> colours;        ///< wall ink colours; empty: dark pixels are ink
  double colourTolerance = 60.0;   ///< RGB distance (0..441) from the line between a wall colour and white
  double minCoverage = 0.5;        ///< fraction (0..1] of a pixel a wall colour must cover
  int darkThreshold = 128;         ///< with no colours: luminance below this is ink
  int reduce = 1;                  ///< pixels per output pixel (>= 1), ANY rule
  double closeGap = 0.0;           ///< m: closing disc diameter (0: no closing; kCloseMeasured: the ink's outline spacing + 2 pixels)
  double maxWallThickness = 0.0;   ///< m: fill enclosed pockets up to this width (0: no filling)
  double minWallThickness = 0.10;  ///< m: opening disc diameter (0: no opening)
  double minArea = 0.0;            ///< m^2: smaller wall pieces are dropped (0: keep all)
  bool wallLikeOnly = false;       ///< step 7: drop solid blocks (neither elongated nor open)
};

/// The options a building implies, whatever the drawing (the closing measured from it): walls are 0.10 to 0.45 m thick (thinner
/// strokes are annotation; pockets up to 0.45 m wide between two outlines are wall interiors), a
/// wall piece is at least 0.05 m^2 and no solid block (step 7), and pixels of about 1 cm (reduce = the scale / 100 px/m,
/// rounded, at least 1) resolve the thinnest wall ten times over. A pixel is ink from a quarter's
/// coverage on: a one-pixel outline that straddles two pixels covers each by half, which rounding
/// can put just under one half, and a broken outline would leave its wall unfilled. No colour:
/// chooseWallInks().
[[nodiscard]] WallExtractionOptions buildingWallOptions(double pixelsPerMetre);

struct WallExtractionReport {
  int width = 0, height = 0;        ///< of the output (pixels)
  double pixelsPerMetre = 0.0;      ///< of the output (input scale / reduce)
  std::size_t inkPixels = 0;        ///< ink after the reduction
  std::size_t filledPixels = 0;     ///< added by filling outlined walls
  std::size_t droppedPixels = 0;    ///< removed by step 7 (solid blocks)
  double outlineSpacing = 0.0;      ///< m: the measured spacing of outline pairs (kCloseMeasured; 0: none found)
  double closeGap = 0.0;            ///< m: the closing used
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

/// One ink of a drawing, as chooseWallInks() found and judged it.
struct InkCandidate {
  Rgb colour;                  ///< the ink at full coverage (the strongest of its pixels)
  std::size_t pixels = 0;      ///< pixels of this ink at any coverage (anti-aliased edges included)
  double wallArea = 0.0;       ///< m^2 left by the extraction with this ink alone
  double wallLikeArea = 0.0;   ///< m^2 of it in wall-like pieces (long, and thin or open: see chooseWallInks)
  int rooms = 0;               ///< rooms its walls enclose (judgeWalls)
  bool chosen = false;
};

/// The wall inks chooseWallInks() picked, every candidate with its figures, and the reason in words.
struct InkChoice {
  std::vector<Rgb> colours;               ///< empty when no ink looks like walls
  std::vector<InkCandidate> candidates;   ///< by decreasing wallLikeArea
  std::string why;
};

/// Which colours of a drawing are its walls, found from the drawing itself.
///  1. *Inks*: every pixel darker than the paper has a direction from white, p - w = a (c - w),
///     that is the same for an ink c at any coverage a (anti-aliasing, transparency), so pixels
///     are grouped by that direction (quantised to quarters of its largest component) and each
///     group is one ink, its colour the strongest pixel's. Groups with fewer than 0.2 % of the
///     ink pixels (and 200 pixels) are mixtures or specks.
///  2. *Walls*: for each ink (the 8 largest), the walls are extracted with that ink alone and
///     `geometry` (fill outlines, open, drop specks: the options' thicknesses), at about 3 cm per
///     pixel; a piece of the result is wall-like when it is at least 1.5 m long (its bounding
///     box's diagonal) and either elongated (its second moments' ratio at least 16: a straight wall)
///     or open (it covers at most 35 % of its bounding box: a network of walls). Text, hatching,
///     dimension lines and furniture leave no such pieces: thin strokes vanish in the opening, small
///     symbols are dropped, filled blocks (a stair drawn as treads) are neither elongated nor open.
///  3. *Choice*: walls enclose rooms. The ink whose walls alone enclose the most rooms
///     (judgeWalls: enclosed spaces once doorways are closed), the most wall-like area breaking
///     ties; then any other ink that encloses rooms of its own, has at least half that wall-like
///     area and, added, makes the walls enclose a quarter more rooms and at least two (exterior
///     and interior walls in two colours). An ink that encloses nothing alone (glazing, railings:
///     they close a facade's window gaps) is never added; give such inks with --colour. None when no ink leaves
///     wall-like strokes.
/// `geometry.colours` is ignored; the other options are used as given.
[[nodiscard]] InkChoice chooseWallInks(const Image& image, double pixelsPerMetre, const WallExtractionOptions& geometry);

/// Whether an extracted walls image looks like a building's walls, and what it found.
struct WallPlausibility {
  bool plausible = false;
  double wallArea = 0.0;        ///< m^2
  double inkBoxArea = 0.0;      ///< m^2 of the bounding box of the drawing's ink
  double wallFraction = 0.0;    ///< wallArea / inkBoxArea
  int rooms = 0;                ///< enclosed spaces once doorways (up to 1 m) are closed, of at least 0.5 m^2 then
  std::string problem;          ///< empty when plausible; else what is wrong
};
/// Judges `walls` (0 wall) at `pixelsPerMetre`: implausible when there is no wall, when the walls
/// cover less than 0.5 % or more than 60 % of the ink's bounding box (`inkBox`: pixels, in the
/// walls image's frame; the whole image when empty), or when they enclose no room.
[[nodiscard]] WallPlausibility judgeWalls(const GreyImage& walls, double pixelsPerMetre,
                                         const Eigen::AlignedBox2i& inkBox = Eigen::AlignedBox2i());

/// The bounding box (pixels) of a drawing's non-paper pixels, in the frame of an image reduced by
/// `reduce` (empty box when the drawing is blank).
[[nodiscard]] Eigen::AlignedBox2i inkBoundingBox(const Image& image, int reduce = 1);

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
  std::string floorId;                               ///< the floor's key in fp.json ("302")
  std::string image;                                 ///< resolved path of the drawing
  double pixelsPerMetre = 0.0;                       ///< S
  std::vector<std::vector<Eigen::Vector2d>> walls;   ///< wall rectangles (4 corners each)
  std::vector<std::vector<Eigen::Vector2d>> slabs;   ///< slab outlines
};
/// Reads the first floor of an MLStructFP JSON file (its rects and slabs of that floor) through
/// `reader` (e.g. io::tryReadTextFile). InputError naming the file when it cannot be read, and the
/// key for missing or mistyped values; std::invalid_argument when `reader` is empty.
[[nodiscard]] MlstructPlan readMlstructPlan(const std::string& path, const TextReader& reader);
/// Every floor of an MLStructFP JSON file, in the file's order, each with its id
/// (MlstructPlan::floorId), drawing, scale and its own rects and slabs. Errors as readMlstructPlan.
[[nodiscard]] std::vector<MlstructPlan> readMlstructPlans(const std::string& path, const TextReader& reader);

}  // namespace voxnav
