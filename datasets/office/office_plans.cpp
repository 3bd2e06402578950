/// \file office_plans.cpp
/// \brief Draws the office building's floor plans (datasets/office/).
///
/// What: the seven images and the config of the three-storey office that stands in for the paper's
/// Arboretum Professional Centre: a ground slab, two floor slabs and a roof (black = slab, white =
/// nothing, grey = a stair tread standing on the slab), and the walls of each storey (black =
/// wall), 1557 x 2022 pixels at 20 pixels per foot, with office.json telling the floor plan builder
/// the heights (docs/floorplans.md).
///
/// How: the building is a list of rectangles in world metres (x east, y north), each snapped to
/// whole voxels (3 pixels) and filled into an OpenCV matrix (image row 0 = the north edge). Walls
/// are drawn first and doors cut out of them afterwards, with exactly the wall's own coordinates
/// across the wall, so a door always opens the whole thickness. No anti-aliasing and no text: the
/// slab images hold exactly the levels of the config (the builder refuses any other), and the
/// images are the same bytes on every run, which the dataset test checks against the committed
/// files.
///
/// The layout (README.md has the tables): outer walls 0.30 m, inner 0.14 m; bands of offices
/// 5 m deep along the four facades; a ring corridor 1.8 m wide around a core holding two
/// stairwells (A: ground to second floor, climbing north, in the west of the core; B: second to
/// third, climbing south, in the east), two toilets, the elevator shaft (a hole in every slab,
/// closed by walls on every storey) with a lobby passage across the core, and two core rooms. The
/// ground floor has the lobby behind the main entrance (south facade) and a passage from the ring
/// to the emergency exit (east facade, near the south-east corner). Each flight has 16 risers of
/// 0.18 m (2.88 m from floor to floor), 15 treads of 6 voxels (0.274 m), 1.42 m wide.
///
/// Cost: seven 3.1 MB images, a few hundred rectangle fills; PNG encoding dominates (about 0.1 s).

#include "office_plans.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <opencv2/core.hpp>

#include <voxnav/core/image.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/text_file.h>

namespace voxnav::office {
namespace {

constexpr std::uint8_t kBlack = 0;
constexpr std::uint8_t kWhite = 255;
constexpr int kTreadVoxels = 6;  // 0.274 m
constexpr int kRisers = 16;
constexpr double kRiser = 0.18;
constexpr double kSlab = 0.32;    // slab thickness (m), 7 voxels
constexpr double kStorey = 2.88;  // floor to floor (m), 63 voxels
constexpr double kGroundTop = 0.32;

/// Grey level of tread k (1..15) in the slab images.
int treadLevel(int k) { return 16 * k; }

/// Metres -> whole voxels (nearest).
int vox(double m) { return static_cast<int>(std::lround(m / kVoxelSize)); }
/// Metres snapped to the voxel grid.
double snap(double m) { return vox(m) * kVoxelSize; }
Box2 snapped(const Box2& b) { return {snap(b.x0), snap(b.y0), snap(b.x1), snap(b.y1)}; }

// The layout, metres (before snapping).
constexpr double kOX0 = 0.50, kOX1 = 23.20, kOY0 = 1.50, kOY1 = 30.30;  // outer faces of the outer walls
constexpr double kIX0 = 0.80, kIX1 = 22.90, kIY0 = 1.80, kIY1 = 30.00;  // inner faces
constexpr double kT = 0.14;                                               // inner walls
// Core: walls x 7.74 / 15.82, y 8.74 / 22.92 (each kT thick); inside x 7.88-15.82, y 8.88-22.92.
constexpr double kCoreX0 = 7.74, kCoreX1 = 15.82, kCoreY0 = 8.74, kCoreY1 = 22.92;
// Stairwells inside the core: A x 7.88-9.28, B x 14.42-15.82, both y 8.88-15.88.
constexpr double kAX0 = 7.88, kAX1 = 9.28, kBX0 = 14.42, kBX1 = 15.82;
constexpr double kWellY0 = 8.88, kWellY1 = 15.88;
constexpr double kRunLow = 10.28;  // south end of both runs (A's foot, B's top)
const Box2 kElevator{10.85, 15.00, 12.85, 17.00};
const Box2 kMainDoor{11.10, kOY0, 12.60, kIY0};
const Box2 kEmergencyDoor{kIX1, 7.30, kOX1, 8.40};
const Box2 kPorch{10.50, 0.40, 13.20, kOY0};

/// Voxel rows of stair tread k (1..15) along y: [first, last).
std::pair<int, int> treadRows(bool climbsNorth, int k) {
  const int low = vox(kRunLow);
  const int high = low + (kRisers - 1) * kTreadVoxels;
  if (climbsNorth) return {low + kTreadVoxels * (k - 1), low + kTreadVoxels * k};
  return {high - kTreadVoxels * k, high - kTreadVoxels * (k - 1)};
}
double runHigh() { return (vox(kRunLow) + (kRisers - 1) * kTreadVoxels) * kVoxelSize; }

/// One image being drawn.
class Canvas {
 public:
  Canvas(std::string file, std::uint8_t fill) : file_(std::move(file)), mat_(kHeightPx, kWidthPx, CV_8UC1, cv::Scalar(fill)) {}

  /// Fills world box b (m, snapped to voxels) with `value`.
  void fill(const Box2& b, std::uint8_t value) { fillVoxels(vox(b.x0), vox(b.y0), vox(b.x1), vox(b.y1), value); }
  /// Fills voxel columns [vx0, vx1) x [vy0, vy1) (y north) with `value`.
  void fillVoxels(int vx0, int vy0, int vx1, int vy1, std::uint8_t value) {
    const int c0 = kDownscale * vx0, c1 = kDownscale * vx1;
    const int r0 = kHeightPx - kDownscale * vy1, r1 = kHeightPx - kDownscale * vy0;
    const cv::Rect r = cv::Rect(c0, r0, c1 - c0, r1 - r0) & cv::Rect(0, 0, kWidthPx, kHeightPx);
    if (r.area() > 0) mat_(r).setTo(cv::Scalar(value));
  }

  [[nodiscard]] PlanImage image() const {
    PlanImage im;
    im.file = file_;
    im.width = mat_.cols;
    im.height = mat_.rows;
    im.pixels.assign(mat_.data, mat_.data + mat_.total());
    return im;
  }

 private:
  std::string file_;
  cv::Mat mat_;
};

// Walls and doors: a horizontal wall (along x) with its south face at y, a vertical one (along y)
// with its west face at x; doors cut the same band across the wall.
Box2 hwall(double y, double x0, double x1) { return {x0, y, x1, y + kT}; }
Box2 vwall(double x, double y0, double y1) { return {x, y0, x + kT, y1}; }
Box2 hdoor(double y, double xc, double w) { return {xc - w / 2, y, xc + w / 2, y + kT}; }
Box2 vdoor(double x, double yc, double w) { return {x, yc - w / 2, x + kT, yc + w / 2}; }

constexpr double kDoor = 0.90;      // office doors
constexpr double kWellDoor = 1.10;  // stairwell doors

PlanImage drawWalls(int storey) {
  static const char* kNames[] = {"walls_ground.png", "walls_second.png", "walls_third.png"};
  Canvas c(kNames[storey], kWhite);
  std::vector<Box2> walls, doors;
  const bool ground = storey == 0, third = storey == 2;

  // Outer walls.
  walls.push_back({kOX0, kOY0, kOX1, kIY0});
  walls.push_back({kOX0, kIY1, kOX1, kOY1});
  walls.push_back({kOX0, kOY0, kIX0, kOY1});
  walls.push_back({kIX1, kOY0, kOX1, kOY1});

  // The office bands along the facades and the corridor walls facing the ring.
  walls.push_back(hwall(6.80, kIX0, kIX1));   // south band
  walls.push_back(hwall(24.86, kIX0, kIX1));  // north band
  walls.push_back(vwall(5.80, 6.80, 25.00));  // west band
  walls.push_back(vwall(17.76, 6.80, 25.00)); // east band
  for (double x : {7.00, 10.00, 13.56, 16.56}) walls.push_back(vwall(x, kIY0, 6.80));
  for (double y : {10.40, 14.00, 17.60, 21.20}) walls.push_back(hwall(y, kIX0, 5.80));
  if (ground) {
    for (double y : {8.74, 12.80, 16.80, 20.80}) walls.push_back(hwall(y, 17.90, kIX1));
  } else {
    for (double y : {10.40, 14.00, 17.60, 21.20}) walls.push_back(hwall(y, 17.90, kIX1));
  }
  if (!third) {
    for (double x : {7.00, 10.50, 13.20, 16.56}) walls.push_back(vwall(x, 25.00, kIY1));
  }

  // The core: its outer walls, the stairwells, toilets, elevator shaft, lobby passage, two rooms.
  walls.push_back(hwall(kCoreY0, kCoreX0, kCoreX1 + kT));
  walls.push_back(hwall(kCoreY1, kCoreX0, kCoreX1 + kT));
  walls.push_back(vwall(kCoreX0, kCoreY0, kCoreY1 + kT));
  walls.push_back(vwall(kCoreX1, kCoreY0, kCoreY1 + kT));
  walls.push_back(vwall(kAX1, kWellY0, kWellY1 + kT));          // stairwell A, east wall
  walls.push_back(hwall(kWellY1, kAX0, kAX1 + kT));             // stairwell A, north wall
  walls.push_back(vwall(kBX0 - kT, kWellY0, kWellY1 + kT));     // stairwell B, west wall
  walls.push_back(hwall(kWellY1, kBX0 - kT, kBX1));             // stairwell B, north wall
  walls.push_back(vwall(11.78, kWellY0, 14.66));                // between the toilets
  walls.push_back(hwall(14.66, kAX1 + kT, kBX0 - kT));          // toilets, north wall
  walls.push_back({10.65, 14.80, 13.05, 17.20});                // elevator shaft (its inside cut below)
  walls.push_back(hwall(19.00, kAX0, kCoreX1));                 // lobby passage / core rooms
  walls.push_back(vwall(11.78, 19.14, kCoreY1));                // between the core rooms

  // Doors, storey by storey.
  for (double yc : {8.67, 12.27, 15.87, 19.47, 23.10}) doors.push_back(vdoor(5.80, yc, kDoor));
  if (ground) {
    for (double yc : {10.84, 14.87, 18.87, 22.90}) doors.push_back(vdoor(17.76, yc, kDoor));
  } else {
    for (double yc : {8.67, 12.27, 15.87, 19.47, 23.10}) doors.push_back(vdoor(17.76, yc, kDoor));
  }
  for (double xc : {6.47, 8.57, 15.13, 17.23}) doors.push_back(hdoor(6.80, xc, kDoor));
  if (ground) {
    doors.push_back({10.14, 6.80, 13.56, 6.80 + kT});  // the lobby opens onto the corridor
  } else {
    doors.push_back(hdoor(6.80, 11.85, kDoor));
  }
  if (third) {
    doors.push_back(hdoor(24.86, 8.60, 2.0));  // the open-plan office: two wide openings
    doors.push_back(hdoor(24.86, 15.10, 2.0));
  } else {
    for (double xc : {6.47, 8.82, 11.92, 14.95, 17.23}) doors.push_back(hdoor(24.86, xc, kDoor));
  }
  for (double xc : {10.60, 13.10}) doors.push_back(hdoor(kCoreY0, xc, kDoor));  // toilets
  doors.push_back(vdoor(kCoreX0, 18.10, 1.60));                                 // lobby passage, west
  doors.push_back(vdoor(kCoreX1, 18.10, 1.60));                                 // lobby passage, east
  for (double xc : {8.95, 14.75}) doors.push_back(hdoor(19.00, xc, kDoor));     // core rooms
  doors.push_back(kElevator);                                                   // the shaft is open inside
  switch (storey) {
    case 0:
      doors.push_back(hdoor(kCoreY0, 0.5 * (kAX0 + kAX1), kWellDoor));  // stair A, foot
      doors.push_back(vdoor(kCoreX1, 15.15, kDoor));                     // the room under stair B
      doors.push_back(kMainDoor);
      doors.push_back(kEmergencyDoor);
      doors.push_back({17.76, 6.80 + kT, 17.90, 8.74});  // the passage to the emergency exit
      break;
    case 1:
      doors.push_back(vdoor(kCoreX0, 15.15, kWellDoor));  // stair A, top landing
      doors.push_back(vdoor(kCoreX1, 15.15, kWellDoor));  // stair B, foot
      break;
    default:
      doors.push_back(vdoor(kCoreX0, 15.15, kDoor));                     // storage above stair A
      doors.push_back(hdoor(kCoreY0, 0.5 * (kBX0 + kBX1), kWellDoor));  // stair B, top landing
      break;
  }
  for (const Box2& w : walls) c.fill(w, kBlack);
  for (const Box2& d : doors) c.fill(d, kWhite);
  return c.image();
}

/// The slab of `index` (0 ground, 1 second, 2 third, 3 roof).
PlanImage drawSlab(int index) {
  static const char* kNames[] = {"slab_ground.png", "slab_second.png", "slab_third.png", "slab_roof.png"};
  Canvas c(kNames[index], kWhite);
  c.fill({kOX0, kOY0, kOX1, kOY1}, kBlack);
  if (index == 0) c.fill(kPorch, kBlack);
  c.fill(kElevator, kWhite);
  // Stair A stands on the ground slab and rises through a hole in the second floor slab (over its
  // foot landing and run); stair B stands on the second floor slab and rises through the third's.
  const auto treads = [&](double x0, double x1, bool north) {
    for (int k = 1; k < kRisers; ++k) {
      const auto [r0, r1] = treadRows(north, k);
      c.fillVoxels(vox(x0), r0, vox(x1), r1, static_cast<std::uint8_t>(treadLevel(k)));
    }
  };
  if (index == 0) treads(kAX0, kAX1, true);
  if (index == 1) {
    c.fill({kAX0, kWellY0, kAX1, runHigh()}, kWhite);
    treads(kBX0, kBX1, false);
  }
  if (index == 2) c.fill({kBX0, kRunLow, kBX1, kWellY1}, kWhite);
  return c.image();
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string configText() {
  std::ostringstream s;
  std::string steps;
  for (int k = 1; k < kRisers; ++k) {
    steps += (k > 1 ? ", " : "") + std::string("\"") + std::to_string(treadLevel(k)) + "\": " + number(kRiser * k);
  }
  const char* slabs[] = {"slab_ground.png", "slab_second.png", "slab_third.png", "slab_roof.png"};
  s << "{\n"
    << "  \"_comment\": \"Generated by make_office_plans (datasets/office/office_plans.cpp): do not edit.\",\n"
    << "  \"name\": \"office\",\n"
    << "  \"scale\": { \"pixels_per_foot\": 20 },\n"
    << "  \"downscale\": " << kDownscale << ",\n"
    << "  \"origin\": [0.0, 0.0],\n"
    << "  \"slabs\": [\n";
  for (int i = 0; i < 4; ++i) {
    s << "    { \"image\": \"" << slabs[i] << "\", \"elevation\": " << number(kGroundTop + kStorey * i)
      << ", \"thickness\": " << number(kSlab);
    if (i < 2) s << ",\n      \"steps\": { " << steps << " } }";
    else s << " }";
    s << (i < 3 ? ",\n" : "\n");
  }
  s << "  ],\n"
    << "  \"storeys\": [\n";
  const char* walls[] = {"walls_ground.png", "walls_second.png", "walls_third.png"};
  for (int i = 0; i < 3; ++i) {
    s << "    { \"walls\": \"" << walls[i] << "\", \"slab\": " << i << ", \"height\": " << number(kStorey) << " }"
      << (i < 2 ? ",\n" : "\n");
  }
  s << "  ],\n"
    << "  \"roof\": { \"slab\": 3 }\n"
    << "}\n";
  return s.str();
}

}  // namespace

OfficePlans drawOfficePlans() {
  OfficePlans p;
  for (int i = 0; i < 4; ++i) p.images.push_back(drawSlab(i));
  for (int i = 0; i < 3; ++i) p.images.push_back(drawWalls(i));
  p.config = configText();
  return p;
}

std::vector<std::string> writeOfficePlans(const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const OfficePlans plans = drawOfficePlans();
  std::vector<std::string> written;
  for (const PlanImage& im : plans.images) {
    GreyImage g(im.width, im.height);
    g.pixels = im.pixels;
    io::writePng((fs::path(dir) / im.file).string(), g, 9);  // level 9: the committed files' bytes
    written.push_back(im.file);
  }
  io::writeTextFile((fs::path(dir) / kConfigFile).string(), plans.config);
  written.emplace_back(kConfigFile);
  return written;
}

PlanImage readPlanImage(const std::string& path) {
  GreyImage g = io::readGreyImage(path);
  PlanImage im;
  im.file = std::filesystem::path(path).filename().string();
  im.width = g.width;
  im.height = g.height;
  im.pixels = std::move(g.pixels);
  return im;
}

const OfficeFacts& officeFacts() {
  static const OfficeFacts facts = [] {
    OfficeFacts f;
    const char* names[] = {"ground floor", "second floor", "third floor"};
    for (int i = 0; i < 3; ++i) {
      const double top = snap(kGroundTop + kStorey * i);
      f.storeys.push_back({names[i], top, snap(kGroundTop + kStorey * (i + 1) - kSlab)});
    }
    f.slabThickness = snap(kSlab);
    f.roofTop = snap(kGroundTop + 3 * kStorey);
    f.footprint = snapped({kOX0, kOY0, kOX1, kOY1});
    f.elevatorHole = snapped(kElevator);
    const double tread = kTreadVoxels * kVoxelSize;
    Stair a{"stair A", 0, {snap(kAX0), snap(kRunLow), snap(kAX1), runHigh()}, true, kRisers, kRiser, tread, snap(kAX1) - snap(kAX0)};
    Stair b{"stair B", 1, {snap(kBX0), snap(kRunLow), snap(kBX1), runHigh()}, false, kRisers, kRiser, tread, snap(kBX1) - snap(kBX0)};
    f.stairs = {a, b};
    // The exit point: the centre (x, y) of the door's middle voxel column (the lower one where the
    // door is an even number of voxels across), on top of the floor voxel.
    const auto exitOf = [&](const std::string& name, const Box2& door) {
      const int cx = (vox(door.x0) + vox(door.x1) - 1) / 2, cy = (vox(door.y0) + vox(door.y1) - 1) / 2;
      return Exit{name, {(cx + 0.5) * kVoxelSize, (cy + 0.5) * kVoxelSize, f.storeys[0].floorZ}, snapped(door)};
    };
    f.mainEntrance = exitOf("main entrance", kMainDoor);
    f.emergencyExit = exitOf("emergency exit", kEmergencyDoor);
    return f;
  }();
  return facts;
}

}  // namespace voxnav::office
