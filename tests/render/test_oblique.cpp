// renderOblique: size and framing, exact coverage (against a ray-casting reference), cut-aways,
// colourings and overlays.

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <voxnav/render/oblique.h>

#include "test_worlds.h"

namespace voxnav {
namespace {

// The background is what the top-left corner shows (a margin, when there is no title).
Rgb background(const Image& im) { return im.at(0, 0); }

// Pixels in rows [y0, y1) that are not the background.
std::size_t drawnPixels(const Image& im, int y0 = 0, int y1 = -1) {
  if (y1 < 0) y1 = im.height;
  const Rgb bg = background(im);
  std::size_t n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < im.width; ++x) n += im.at(x, y) != bg ? 1 : 0;
  }
  return n;
}

std::size_t countInRows(const Image& im, Rgb c, int y0, int y1) {
  std::size_t n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < im.width; ++x) n += im.at(x, y) == c ? 1 : 0;
  }
  return n;
}

VoxelModel singleVoxel() {
  VoxelModel m(GridGeometry({3, 3, 3}, {0, 0, 0}, 0.1), kAir);
  m.at(1, 1, 1) = kHard;
  return m;
}

// The colour of an uncut hard top face, read from a picture instead of restating a constant.
Rgb hardTopColour() {
  ObliqueView v;
  v.elevationDeg = 90;
  v.azimuthDeg = 270;
  v.pixelsPerVoxel = 20;
  v.outlines = false;
  const VoxelModel m = singleVoxel();
  const Image im = renderOblique(m, ClassScheme::Model, v);
  const ObliqueFrame f = obliqueFrame(m, ClassScheme::Model, v);
  const Eigen::Vector2d c = f.toPixel(m.geometry().center({1, 1, 1}));
  return im.at(static_cast<int>(c.x()), static_cast<int>(c.y()));
}

TEST(RenderOblique, HasTheRequestedWidthAndAHeightThatFollows) {
  const VoxelModel house = test::twoStoreyHouse();
  ObliqueView v;
  v.width = 800;
  const Image im = renderOblique(house, ClassScheme::Model, v);
  const ObliqueFrame f = obliqueFrame(house, ClassScheme::Model, v);
  EXPECT_EQ(im.width, 800);
  EXPECT_EQ(im.height, f.height);
  EXPECT_EQ(im.pixels.size(), 800u * static_cast<std::size_t>(im.height));
  // The house's projected box is taller than wide on screen at this view; the picture follows.
  EXPECT_GT(im.height, 800);
  EXPECT_LT(im.height, 2400);
  // Not blank: the model covers a good part of its scene.
  const std::size_t drawn = drawnPixels(im, f.sceneTop, f.sceneTop + f.sceneHeight);
  EXPECT_GT(drawn, static_cast<std::size_t>(0.3 * 800 * f.sceneHeight));
}

TEST(RenderOblique, PixelsPerVoxelSetsTheScaleAndTheWidthFollows) {
  const VoxelModel house = test::twoStoreyHouse();
  ObliqueView v;
  v.pixelsPerVoxel = 2.0;
  const ObliqueFrame f = obliqueFrame(house, ClassScheme::Model, v);
  EXPECT_NEAR(f.pixelsPerMetre, 2.0 / 0.05, 1e-9);
  const Image im = renderOblique(house, ClassScheme::Model, v);
  EXPECT_EQ(im.width, f.width);
  // Projected width of the house's box: 120 and 90 voxels seen along the camera's right axis.
  const double boxWidth = 120 * std::abs(f.right.x()) + 90 * std::abs(f.right.y());
  EXPECT_NEAR(im.width, boxWidth * 2.0, 80.0);  // plus two margins
}

TEST(RenderOblique, OneVoxelCoversTheProjectedAreaOfItsThreeFaces) {
  const VoxelModel m = singleVoxel();
  ObliqueView v;
  v.pixelsPerVoxel = 40;
  v.outlines = false;
  const Image im = renderOblique(m, ClassScheme::Model, v);
  const ObliqueFrame f = obliqueFrame(m, ClassScheme::Model, v);
  // Orthographic projected area of a unit cube: |d.x| + |d.y| + |d.z| voxel faces, d = toCamera.
  const double ppv = 40.0;
  const Eigen::Vector3d d = f.toCamera;
  const double expected = ppv * ppv * (std::abs(d.x()) + std::abs(d.y()) + std::abs(d.z()));
  const double drawn = static_cast<double>(drawnPixels(im));
  EXPECT_NEAR(drawn, expected, 0.02 * expected);
  // The top face alone: ppv^2 * |d.z| pixels of the top colour.
  const Eigen::Vector2d c = f.toPixel(m.geometry().center({1, 1, 1}) + Eigen::Vector3d(0, 0, 0.05));
  const Rgb top = im.at(static_cast<int>(c.x()), static_cast<int>(c.y()));
  EXPECT_NEAR(static_cast<double>(im.count(top)), ppv * ppv * std::abs(d.z()), 0.03 * ppv * ppv * std::abs(d.z()));
  // Three shades: top, and two different side shades.
  std::vector<Rgb> colours;
  for (const Rgb& p : im.pixels) {
    if (p != background(im) && std::find(colours.begin(), colours.end(), p) == colours.end()) colours.push_back(p);
  }
  EXPECT_EQ(colours.size(), 3u);
}

TEST(RenderOblique, AdjacentFacesLeaveNoGapsAtAnyAngle) {
  // A solid box drawn at awkward scales: every background pixel must be reachable from the
  // border (no holes inside the silhouette).
  VoxelModel m(GridGeometry({12, 9, 7}, {0, 0, 0}, 0.05), kAir);
  test::box(m, 1, 11, 1, 8, 1, 6);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> az(0, 360), el(5, 89), ppv(0.9, 7.3);
  for (int trial = 0; trial < 40; ++trial) {
    ObliqueView v;
    v.azimuthDeg = az(rng);
    v.elevationDeg = el(rng);
    v.pixelsPerVoxel = trial < 4 ? 2.5 : ppv(rng);  // 2.5 puts voxel edges on pixel centres
    if (trial < 4) v.azimuthDeg = 90.0 * trial, v.elevationDeg = 90;
    const Image im = renderOblique(m, ClassScheme::Model, v);
    const Rgb bg = background(im);
    std::vector<std::uint8_t> seen(im.pixels.size(), 0);
    std::vector<std::pair<int, int>> stack{{0, 0}};
    seen[0] = 1;
    while (!stack.empty()) {
      const auto [x, y] = stack.back();
      stack.pop_back();
      const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
      for (const auto& q : nb) {
        if (!im.contains(q[0], q[1])) continue;
        const std::size_t i = static_cast<std::size_t>(q[0]) + static_cast<std::size_t>(im.width) * q[1];
        if (seen[i] || im.pixels[i] != bg) continue;
        seen[i] = 1;
        stack.emplace_back(q[0], q[1]);
      }
    }
    std::size_t holes = 0;
    for (std::size_t i = 0; i < im.pixels.size(); ++i) holes += (im.pixels[i] == bg && !seen[i]) ? 1 : 0;
    EXPECT_EQ(holes, 0u) << "azimuth " << v.azimuthDeg << " elevation " << v.elevationDeg << " ppv " << v.pixelsPerVoxel;
  }
}

TEST(RenderOblique, TopViewOfASlabCoversExactlyItsPixels) {
  // Seen from straight above with +x to the right, a 20 x 20 slab at 2.5 px per voxel has voxel
  // edges exactly on pixel centres; the half-open rule gives exactly 50 x 50 pixels.
  VoxelModel m(GridGeometry({20, 20, 1}, {0, 0, 0}, 0.05), kHard);
  ObliqueView v;
  v.azimuthDeg = 270;
  v.elevationDeg = 90;
  v.pixelsPerVoxel = 2.5;
  v.outlines = false;
  const Image im = renderOblique(m, ClassScheme::Model, v);
  EXPECT_EQ(drawnPixels(im), 2500u);
}

TEST(RenderOblique, OutlinesFollowTheSilhouetteNotTheVoxelsOfAFlatFace) {
  // Voxels smaller than a pixel: adjacent pixels skip voxels, yet a flat face gets no lines.
  VoxelModel m(GridGeometry({400, 6, 80}, {0, 0, 0}, 0.05), kAir);
  test::box(m, 0, 400, 0, 6, 0, 80);
  ObliqueView v;
  v.width = 200;  // a voxel step along x is about 0.7 pixels
  const Image lined = renderOblique(m, ClassScheme::Model, v);
  v.outlines = false;
  const Image plain = renderOblique(m, ClassScheme::Model, v);
  const ObliqueFrame f = obliqueFrame(m, ClassScheme::Model, v);
  ASSERT_LT(f.pixelsPerMetre * 0.05 * std::hypot(f.right.x(), f.up.x()), 1.0) << "an x step is under a pixel";
  std::size_t differing = 0;
  for (std::size_t i = 0; i < lined.pixels.size(); ++i) differing += lined.pixels[i] != plain.pixels[i] ? 1 : 0;
  EXPECT_GT(differing, 100u) << "the silhouette is lined";
  EXPECT_LT(differing, static_cast<std::size_t>(2 * (f.width + f.sceneHeight))) << "and nothing else";
}

// Reference: for a pixel centre, intersect the viewing ray with every drawn voxel's box, grown
// by `grow` voxels on every side, and take the nearest: returns its index (or -1) and the axis of
// the face the ray enters through.
struct RefHit {
  long voxel = -1;
  int axis = -1;
  [[nodiscard]] bool operator==(const RefHit& o) const { return voxel == o.voxel && axis == o.axis; }
};
RefHit castRay(const VoxelModel& m, const Eigen::Vector3d& o, const Eigen::Vector3d& dir, double grow) {
  RefHit best;
  double bestT = std::numeric_limits<double>::infinity();
  const Eigen::Vector3i d = m.dims();
  for (int z = 0; z < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        if (m.at(x, y, z) != kHard) continue;
        double tmin = -1e300, tmax = 1e300;
        int axis = -1;
        const double lo[3] = {double(x), double(y), double(z)};
        for (int a = 0; a < 3; ++a) {
          const double t1 = (lo[a] - grow - o[a]) / dir[a], t2 = (lo[a] + 1 + grow - o[a]) / dir[a];
          const double tn = std::min(t1, t2), tf = std::max(t1, t2);
          if (tn > tmin) tmin = tn, axis = a;
          tmax = std::min(tmax, tf);
        }
        if (tmin <= tmax && tmin < bestT) {
          bestT = tmin;
          best.voxel = static_cast<long>(m.geometry().index(x, y, z));
          best.axis = axis;
        }
      }
    }
  }
  return best;
}

Rgb scaledLike(Rgb c, double f) {
  auto ch = [f](std::uint8_t v) { return static_cast<std::uint8_t>(std::min(255.0, std::floor(v * f + 0.5))); };
  return {ch(c.r), ch(c.g), ch(c.b)};
}

TEST(RenderOblique, AgreesWithARayCastingReferenceOnRandomWorlds) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(0, 1);
  for (int world = 0; world < 10; ++world) {
    VoxelModel m(GridGeometry({7, 6, 5}, {0, 0, 0}, 1.0), kAir);
    for (std::size_t i = 0; i < m.size(); ++i) m[i] = uni(rng) < 0.35 ? kHard : kAir;
    // Every voxel its own colour, so the picture says which voxel each pixel shows.
    DenseGrid<std::uint32_t> labels(m.geometry(), 0);
    VoxelColouring col;
    col.labels = &labels;
    for (std::size_t i = 0; i < m.size(); ++i) {
      labels[i] = static_cast<std::uint32_t>(i + 1);
      col.labelColours[labels[i]] = Rgb{static_cast<std::uint8_t>(60 + 25 * (i % 7)),
                                        static_cast<std::uint8_t>(60 + 25 * ((i / 7) % 6)),
                                        static_cast<std::uint8_t>(60 + 25 * (i / 42))};
    }
    // Air voxels carry labels too, but only hard ones may be drawn: colour only the hard ones.
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (m[i] != kHard) labels[i] = 0;
    }
    ObliqueView v;
    v.azimuthDeg = 360 * uni(rng);
    v.elevationDeg = 10 + 70 * uni(rng);
    v.pixelsPerVoxel = 1.5 + 7.5 * uni(rng);
    v.outlines = false;
    const Image im = renderOblique(m, ClassScheme::Model, v, col);
    const ObliqueFrame f = obliqueFrame(m, ClassScheme::Model, v, col);
    const double eps = 0.08 / v.pixelsPerVoxel;  // fixed-point rounding stays far below this
    std::size_t checked = 0, mismatched = 0;
    for (int py = f.sceneTop; py < f.sceneTop + f.sceneHeight; ++py) {
      for (int px = 0; px < im.width; ++px) {
        const double a = (px + 0.5 - f.offset.x()) / f.pixelsPerMetre;
        const double b = -(py + 0.5 - f.offset.y()) / f.pixelsPerMetre;
        const Eigen::Vector3d o = a * f.right + b * f.up + 1000.0 * f.toCamera;
        // A pixel centre within eps of an edge may go either way: the answer must not depend on it.
        const RefHit hit = castRay(m, o, -f.toCamera, -eps);
        if (!(castRay(m, o, -f.toCamera, eps) == hit)) continue;
        ++checked;
        const Rgb got = im.at(px, py);
        if (hit.voxel < 0) {
          mismatched += got != background(im) ? 1 : 0;
          continue;
        }
        const Rgb c = col.labelColours.at(static_cast<std::uint32_t>(hit.voxel + 1));
        bool ok = false;
        for (double s : {1.0, 0.8, 0.64, 0.55}) {
          if (hit.axis == 2 && s != 1.0) continue;  // top faces are unshaded
          ok = ok || got == scaledLike(c, s);
        }
        mismatched += ok ? 0 : 1;
        if (!ok && mismatched <= 5) {
          const Eigen::Vector3i vc = m.geometry().coords(static_cast<std::size_t>(hit.voxel));
          std::printf("px %d %d: ref voxel (%d %d %d) axis %d colour %d %d %d, got %d %d %d\n", px, py, vc.x(), vc.y(), vc.z(),
                      hit.axis, c.r, c.g, c.b, got.r, got.g, got.b);
        }
      }
    }
    EXPECT_GT(checked, 500u);
    EXPECT_EQ(mismatched, 0u) << "world " << world << ": azimuth " << v.azimuthDeg << " elevation "
                              << v.elevationDeg << " ppv " << v.pixelsPerVoxel;
  }
}

TEST(RenderOblique, CutAwayAboveMaxZRemovesTheUpperStorey) {
  const VoxelModel house = test::twoStoreyHouse();
  ObliqueView v;
  v.pixelsPerVoxel = 4;
  v.frameUncut = true;  // same frame for both, so pixel positions compare
  v.outlines = false;
  const Image full = renderOblique(house, ClassScheme::Model, v);
  const ObliqueFrame f = obliqueFrame(house, ClassScheme::Model, v);
  v.maxZ = 2.0;
  const Image cut = renderOblique(house, ClassScheme::Model, v);
  const ObliqueFrame fc = obliqueFrame(house, ClassScheme::Model, v);
  ASSERT_EQ(full.width, cut.width);
  ASSERT_EQ(f.sceneHeight, fc.sceneHeight);
  const int y0 = f.sceneTop, y1 = f.sceneTop + f.sceneHeight;
  EXPECT_LT(drawnPixels(cut, y0, y1), drawnPixels(full, y0, y1) * 8 / 10);
  // The top of the upper storey's far corner is drawn only in the uncut picture.
  const Eigen::Vector2d p = f.toPixel({0.07, 4.43, 5.29});
  EXPECT_NE(full.at(static_cast<int>(p.x()), static_cast<int>(p.y())), background(full));
  EXPECT_EQ(cut.at(static_cast<int>(p.x()), static_cast<int>(p.y())), background(cut));
  // Uncut, the hard top faces seen are the upper floor's and wall tops; cut, the ground floor's
  // (less of it: the table hides some, and the cut wall tops are drawn in the section tone).
  const Rgb top = hardTopColour();
  const std::size_t topFull = countInRows(full, top, y0, y1), topCut = countInRows(cut, top, y0, y1);
  EXPECT_GT(topFull, 10000u);
  EXPECT_GT(topCut, 10000u);
  std::size_t newTops = 0;  // pixels showing a top face in the cut picture but not the uncut one
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < full.width; ++x) newTops += (cut.at(x, y) == top && full.at(x, y) != top) ? 1 : 0;
  }
  EXPECT_GT(newTops, topCut / 2) << "most top faces seen in the cut picture are new ones (the ground floor)";
  // Faces laid open by the cut are drawn in a darker section tone, not the top colour.
  const Eigen::Vector2d w = f.toPixel({0.075, 2.5, 1.99});  // top of the x = 0 wall at the cut
  const Rgb section = cut.at(static_cast<int>(w.x()), static_cast<int>(w.y()));
  EXPECT_NE(section, top);
  EXPECT_LT(section.r, top.r);
}

TEST(RenderOblique, FramesTheCutModelUnlessAskedForTheUncutFrame) {
  const VoxelModel house = test::twoStoreyHouse();
  ObliqueView v;
  v.pixelsPerVoxel = 3;
  v.maxZ = 2.0;
  const ObliqueFrame tight = obliqueFrame(house, ClassScheme::Model, v);
  v.frameUncut = true;
  const ObliqueFrame whole = obliqueFrame(house, ClassScheme::Model, v);
  // The drawn box loses its layers above the cut: 106 - 40 layers, each ppv * cos(elevation) high.
  const double removed = (106 - 40) * 3.0 * std::cos(40.0 * 3.14159265358979 / 180.0);
  EXPECT_NEAR(whole.sceneHeight - tight.sceneHeight, removed, 2.0);
}

TEST(RenderOblique, LabelColouringShowsTheLabelColour) {
  const VoxelModel house = test::twoStoreyHouse();
  DenseGrid<std::uint32_t> labels(house.geometry(), 0);
  for (int y = 3; y < 87; ++y) {
    for (int x = 3; x < 60; ++x) labels.at(x, y, 1) = 7;  // the floor of room A
  }
  const Rgb green{90, 180, 70};
  VoxelColouring col;
  col.labels = &labels;
  col.labelColours[7] = green;
  col.labelNames[7] = "navigable floor";
  ObliqueView v;
  v.width = 900;
  v.maxZ = 2.0;
  const Image plain = renderOblique(house, ClassScheme::Model, v);
  const Image coloured = renderOblique(house, ClassScheme::Model, v, col);
  const ObliqueFrame f = obliqueFrame(house, ClassScheme::Model, v, col);
  EXPECT_EQ(plain.count(green), 0u);
  EXPECT_GT(countInRows(coloured, green, f.sceneTop, f.sceneTop + f.sceneHeight), 5000u);
  // The legend names the label: its swatch adds the colour below the scene as well.
  EXPECT_GT(countInRows(coloured, green, f.sceneTop + f.sceneHeight, coloured.height), 20u);
}

TEST(RenderOblique, FieldColouringShowsBothEndsOfTheColourMap) {
  VoxelModel slab(GridGeometry({40, 40, 2}, {0, 0, 0}, 0.05), kAir);
  test::box(slab, 0, 40, 0, 40, 0, 1);
  DenseGrid<float> field(slab.geometry(), NAN);
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) field.at(x, y, 0) = 0.05f * static_cast<float>(x);
  }
  VoxelColouring col;
  col.field = &field;
  col.fieldName = "distance (m)";
  ObliqueView v;
  v.width = 700;
  v.elevationDeg = 60;
  const Image im = renderOblique(slab, ClassScheme::Model, v, col);
  const ObliqueFrame f = obliqueFrame(slab, ClassScheme::Model, v, col);
  const int y0 = f.sceneTop, y1 = f.sceneTop + f.sceneHeight;
  EXPECT_GT(countInRows(im, mapColour(ColourMap::Turbo, 0.0), y0, y1), 20u);
  EXPECT_GT(countInRows(im, mapColour(ColourMap::Turbo, 1.0), y0, y1), 20u);
  // An explicit range clamps: with the range [0.5, 1.0] m most of the slab is the low colour.
  col.fieldMin = 0.5f;
  col.fieldMax = 1.0f;
  const Image clamped = renderOblique(slab, ClassScheme::Model, v, col);
  EXPECT_GT(countInRows(clamped, mapColour(ColourMap::Turbo, 0.0), y0, y1),
            3 * countInRows(im, mapColour(ColourMap::Turbo, 0.0), y0, y1));
}

TEST(RenderOblique, CarvedModelsDrawHardAndUnknownButNotTransparent) {
  VoxelModel m(GridGeometry({10, 10, 10}, {0, 0, 0}, 0.05), kTransparent);
  test::box(m, 0, 10, 0, 10, 0, 1, kCarvedHard);  // floor
  test::box(m, 3, 6, 3, 6, 1, 4, kUnknown);       // an unobserved block on it
  ObliqueView v;
  v.pixelsPerVoxel = 20;
  v.outlines = false;
  const Eigen::Vector3d blockTop = m.geometry().center({4, 4, 3}) + Eigen::Vector3d(0, 0, 0.024);
  const Eigen::Vector3d floorTop = m.geometry().center({4, 4, 0}) + Eigen::Vector3d(0, 0, 0.024);
  auto at = [](const Image& im, const ObliqueFrame& f, const Eigen::Vector3d& p) {
    const Eigen::Vector2d q = f.toPixel(p);
    return im.at(static_cast<int>(q.x()), static_cast<int>(q.y()));
  };
  const Image all = renderOblique(m, ClassScheme::Carved, v);
  const ObliqueFrame fAll = obliqueFrame(m, ClassScheme::Carved, v);
  v.showUnknown = false;
  const Image hardOnly = renderOblique(m, ClassScheme::Carved, v);
  const ObliqueFrame fHard = obliqueFrame(m, ClassScheme::Carved, v);
  const Rgb floorColour = at(hardOnly, fHard, floorTop);
  EXPECT_NE(floorColour, background(hardOnly));
  // Where the block stands, the first picture shows it in its own tone, not the floor's.
  const Rgb unknownColour = at(all, fAll, blockTop);
  EXPECT_NE(unknownColour, background(all));
  EXPECT_NE(unknownColour, floorColour);
  // Transparent voxels are never drawn: a model of only transparent voxels is blank (no legend
  // rows either, as the unknown swatch is off).
  const VoxelModel air(GridGeometry({5, 5, 5}, {0, 0, 0}, 0.05), kTransparent);
  const Image blank = renderOblique(air, ClassScheme::Carved, v);
  const ObliqueFrame fBlank = obliqueFrame(air, ClassScheme::Carved, v);
  EXPECT_EQ(drawnPixels(blank, fBlank.sceneTop, fBlank.sceneTop + fBlank.sceneHeight), 0u);
}

TEST(RenderOblique, RoutesBehindAWallAreFaintUnlessDrawnOnTop) {
  VoxelModel m(GridGeometry({40, 40, 32}, {0, 0, 0}, 1.0), kAir);
  test::box(m, 0, 40, 0, 40, 0, 2);
  test::box(m, 20, 22, 0, 40, 2, 30);  // a wall across the view
  const Rgb magenta{255, 0, 255};
  Overlay front, behind;
  front.polylines = {{{10, 5, 2.5}, {10, 35, 2.5}}};
  behind.polylines = {{{30, 5, 2.5}, {30, 35, 2.5}}};
  front.polylineColours = behind.polylineColours = {magenta};
  ObliqueView v;  // from -x, -y: the wall hides x > 22 near the floor
  v.width = 600;
  EXPECT_GT(renderOblique(m, ClassScheme::Model, v, {}, front).count(magenta), 100u);
  EXPECT_EQ(renderOblique(m, ClassScheme::Model, v, {}, behind).count(magenta), 0u);
  behind.depthTest = false;
  EXPECT_GT(renderOblique(m, ClassScheme::Model, v, {}, behind).count(magenta), 100u);
}

TEST(RenderOblique, MisuseIsRefusedNamingTheFunction) {
  const VoxelModel m = singleVoxel();
  ObliqueView v;
  v.elevationDeg = 120;
  try {
    (void)renderOblique(m, ClassScheme::Model, v);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("renderOblique"), std::string::npos);
  }
  DenseGrid<float> wrong(GridGeometry({2, 2, 2}, {0, 0, 0}, 0.1), 0.0f);
  VoxelColouring col;
  col.field = &wrong;
  EXPECT_THROW((void)renderOblique(m, ClassScheme::Model, ObliqueView{}, col), std::invalid_argument);
  EXPECT_THROW((void)renderOblique(VoxelModel(), ClassScheme::Model), std::invalid_argument);
}

}  // namespace
}  // namespace voxnav
