// scanCloudFromOrganised: the angular sampling read off an organised cloud's lattice, and the
// directions of its misses, against the scanner that made it.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// A full-dome scanner of `step` degrees: rows from the zenith to the nadir, a whole turn of columns.
ScannerModel dome(double step) {
  ScannerModel s;
  s.name = "dome";
  s.columns = static_cast<int>(std::lround(360.0 / step));
  s.rows = static_cast<int>(std::lround(180.0 / step)) + 1;
  s.azimuthStartDeg = 0.0;
  s.azimuthStepDeg = step;
  s.elevationMaxDeg = 90.0;
  s.elevationStepDeg = step;
  s.minRange = 0.0;
  s.maxRange = 50.0;
  return s;
}

/// The organised cloud of `scanner` at `pose` inside the box [-3, 4] x [-2, 5] x [-1.5, 1.5] around
/// the world origin (world points as float; NaN through a window in the wall x = 4), row-major as
/// a PCD holds it, or column-major (`transposed`, as PTX's lines are); the misses' true directions.
struct Lattice {
  PointSet points;
  std::vector<Eigen::Vector3d> missDirections;
};
Lattice boxScan(const ScannerModel& scanner, const Pose& pose, bool transposed) {
  const Eigen::Vector3d lo(-3.0, -2.0, -1.5), hi(4.0, 5.0, 1.5);
  Lattice out;
  const int R = scanner.rows, C = scanner.columns;
  out.points.resize(static_cast<std::size_t>(R) * static_cast<std::size_t>(C));
  for (int r = 0; r < R; ++r) {
    for (int c = 0; c < C; ++c) {
      const Eigen::Vector3d d = pose.orientation * scanner.direction(r, c);
      double t = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        if (d[a] > 1e-12) t = std::min(t, (hi[a] - pose.position[a]) / d[a]);
        if (d[a] < -1e-12) t = std::min(t, (lo[a] - pose.position[a]) / d[a]);
      }
      const Eigen::Vector3d p = pose.position + t * d;
      const bool window = std::abs(p.x() - hi.x()) < 1e-9 && p.y() > 0.0 && p.y() < 3.0 && p.z() > -0.5 && p.z() < 1.0;
      const std::size_t i = transposed ? static_cast<std::size_t>(c) * R + r : static_cast<std::size_t>(r) * C + c;
      out.points[i] = window ? Eigen::Vector3f(kNaN, kNaN, kNaN) : p.cast<float>();
    }
  }
  for (std::size_t i = 0; i < out.points.size(); ++i) {
    if (out.points[i].allFinite()) continue;
    const int r = transposed ? static_cast<int>(i % static_cast<std::size_t>(R)) : static_cast<int>(i / static_cast<std::size_t>(C));
    const int c = transposed ? static_cast<int>(i / static_cast<std::size_t>(R)) : static_cast<int>(i % static_cast<std::size_t>(C));
    out.missDirections.push_back(pose.orientation * scanner.direction(r, c));
  }
  return out;
}

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

TEST(OrganisedLattice, StatesTheScannersSamplingAndItsMissesExactlyInEitherLayout) {
  // A full dome at 2 degrees, zenith and nadir rows included (there a float point's azimuth is
  // noise: it must not move a column's azimuth), tilted, so that nothing is axis-aligned.
  const ScannerModel scanner = dome(2.0);
  const Pose pose = Pose::fromYawPitchRoll(Eigen::Vector3d(0.4, 1.1, 0.2), 23.0, 4.0, -3.0);
  for (const bool transposed : {false, true}) {
    Lattice lattice = boxScan(scanner, pose, transposed);
    ASSERT_GT(lattice.missDirections.size(), 50u);
    const int width = transposed ? scanner.rows : scanner.columns, height = transposed ? scanner.columns : scanner.rows;
    const ScanCloud s = scanCloudFromOrganised(std::move(lattice.points), width, height, pose, "dome");
    ASSERT_TRUE(s.sampling.known()) << (transposed ? "column-major" : "row-major");
    EXPECT_TRUE(s.sampling.estimated);
    EXPECT_NEAR(s.sampling.elevationStepDeg, 2.0, 1e-5);
    EXPECT_NEAR(s.sampling.azimuthStepDeg, 2.0, 1e-5);
    EXPECT_NEAR(s.sampling.lowestElevationDeg, -90.0, 1e-3);
    EXPECT_NEAR(s.sampling.highestElevationDeg, 90.0, 1e-3);
    ASSERT_EQ(s.misses.size(), lattice.missDirections.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < s.misses.size(); ++i) worst = std::max(worst, angle(s.misses[i].cast<double>(), lattice.missDirections[i]));
    EXPECT_LT(worst, 1e-5) << "radians";  // float points; before the azimuths were weighted, 0.026
  }
}

TEST(OrganisedLattice, APinholeCamerasCloudStatesNoSampling) {
  // A depth camera's organised cloud: rows of equal image height, not of equal elevation, so the
  // returns scatter about any row's elevation by a large part of the pixel angle; the sampling is
  // then left to estimateSampling (known() false), not read off a lattice it does not have.
  const int W = 160, H = 120;
  const double f = 100.0;  // pixels: a 77 x 62 degree field of view
  PointSet points;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector3d ray(1.0, (W / 2.0 - u - 0.5) / f, (H / 2.0 - v - 0.5) / f);  // x forward
      points.push_back((ray * (3.0 / ray.x())).cast<float>());                             // a wall 3 m ahead
    }
  }
  const ScanCloud s = scanCloudFromOrganised(std::move(points), W, H, Pose(), "camera");
  EXPECT_FALSE(s.sampling.known()) << s.sampling.elevationStepDeg << " x " << s.sampling.azimuthStepDeg;
  EXPECT_EQ(s.points.size(), static_cast<std::size_t>(W * H));
}

}  // namespace
}  // namespace voxnav
