// ScanRegistration: simulated scans of a room moved off their true poses come back; hopeless cases
// (no overlap, a featureless corridor, no iterations left) are not reported converged.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <filesystem>
#include <vector>

#include <voxnav/io/threedtk.h>
#include <voxnav/registration/scan_registration.h>

#include "registration_worlds.h"

namespace voxnav {
namespace {

using test::angleBetweenDeg;

struct RoomScans {
  std::vector<ScanCloud> truth;  ///< A, B, C at their true poses
  std::vector<Eigen::Isometry3d> error;  ///< the world-frame error put on each (identity for A)
  std::vector<ScanCloud> given;  ///< the scans as they arrive: B and C off by 0.3 m and 5 degrees
};

/// Simulated once for the whole suite (the scans are the expensive part under ASan).
const RoomScans& roomScans() {
  static const RoomScans scans = [] {
    RoomScans s;
    const auto scene = test::sceneOf(test::kRoomScript);
    const ScannerModel scanner = test::coarseScanner();
    s.truth.push_back(scanCloudFrom(test::simulate(scene, scanner, "a", test::roomStationA())));
    s.truth.push_back(scanCloudFrom(test::simulate(scene, scanner, "b", test::roomStationB())));
    s.truth.push_back(scanCloudFrom(test::simulate(scene, scanner, "c", test::roomStationC())));
    s.error.push_back(Eigen::Isometry3d::Identity());
    s.error.push_back(test::poseError(test::roomStationB(), {1, -0.7, 0.3}, {0.1, 0.2, 1}));
    s.error.push_back(test::poseError(test::roomStationC(), {-0.4, -1, -0.2}, {-0.2, 0.1, -1}));
    for (std::size_t i = 0; i < s.truth.size(); ++i) {
      ScanCloud g = s.truth[i];
      applyCorrection(g, s.error[i]);
      s.given.push_back(std::move(g));
    }
    return s;
  }();
  return scans;
}

double positionError(const Pose& a, const Pose& b) { return (a.position - b.position).norm(); }

RegistrationResult registerScans(std::vector<ScanCloud> scans, RegistrationMethod method = RegistrationMethod::Gicp) {
  ScanRegistration reg;
  reg.setInputScans(scans);  // borrowed: `scans` outlives compute()
  reg.setMethod(method);
  RegistrationResult r;
  reg.compute(r);
  return r;
}

TEST(ScanRegistration, RecoversPosesOffByThirtyCentimetresAndFiveDegrees) {
  const RoomScans& s = roomScans();
  // The perturbation is what it says.
  EXPECT_NEAR(positionError(s.given[1].pose, s.truth[1].pose), 0.3, 1e-9);
  EXPECT_NEAR(angleBetweenDeg(s.given[1].pose.orientation, s.truth[1].pose.orientation), 5.0, 1e-9);
  const RegistrationResult r = registerScans(s.given);
  ASSERT_EQ(r.scans.size(), 3u);
  EXPECT_TRUE(r.allConverged());
  EXPECT_TRUE(r.scans[0].reference);
  EXPECT_TRUE(r.scans[0].converged);
  EXPECT_TRUE(r.scans[0].correction.isApprox(Eigen::Isometry3d::Identity()));
  for (std::size_t i = 1; i < 3; ++i) {
    const ScanAlignment& a = r.scans[i];
    SCOPED_TRACE(a.name);
    EXPECT_TRUE(a.converged) << a.reason;
    EXPECT_TRUE(a.reason.empty());
    EXPECT_TRUE(a.pclConverged);
    EXPECT_LT(a.iterations, 100);
    // The figure: within 2 cm and 0.2 degrees of the truth.
    EXPECT_LT(positionError(a.corrected, s.truth[i].pose), 0.02);
    EXPECT_LT(angleBetweenDeg(a.corrected.orientation, s.truth[i].pose.orientation), 0.2);
    // The correction undoes the error: about 5 degrees and, at the scanner, about 0.3 m.
    EXPECT_NEAR(a.rotationDeg, 5.0, 0.2);
    EXPECT_NEAR(a.shiftM, 0.3, 0.02);
    EXPECT_TRUE(a.correction.isApprox(a.found));
    // Same surfaces, both 5 cm-downsampled: the RMS is the sampling offset (about s / sqrt(6) =
    // 2 cm for points uniform on a plane against a 5 cm lattice), far below a voxel.
    EXPECT_LT(a.fitness, 0.05 * 0.05);
    EXPECT_NEAR(a.rms * a.rms, a.fitness, 1e-12);
    EXPECT_GT(a.inlierFraction, 0.6);
    EXPECT_GT(a.observability, 0.05);
    EXPECT_GT(a.sourcePoints, 1000u);
    EXPECT_GT(a.targetPoints, 1000u);
    std::printf("[ measured ] gicp %s: position error %.4f m, angle error %.4f deg, fitness %.3g m^2, rms %.4f m, "
                "inliers %.3f, observability %.3f, iterations %d, %.3f s, %zu -> %zu points\n",
                a.name.c_str(), positionError(a.corrected, s.truth[i].pose),
                angleBetweenDeg(a.corrected.orientation, s.truth[i].pose.orientation), a.fitness, a.rms,
                a.inlierFraction, a.observability, a.iterations, a.seconds, a.sourcePoints, a.targetPoints);
  }
  // The union grows: scan C is registered against A and B.
  EXPECT_GT(r.scans[2].targetPoints, r.scans[1].targetPoints);
}

TEST(ScanRegistration, EveryMethodEitherRecoversThePoseOrSaysItDidNot) {
  // ICP and NDT are weaker than GICP on this case (docs/registration.md); whatever they find, a
  // claimed convergence must be a correct one.
  // 10 cm voxels keep this affordable under ASan (GICP at the default 5 cm is the test above).
  const RoomScans& s = roomScans();
  for (const auto m : {RegistrationMethod::Icp, RegistrationMethod::Gicp, RegistrationMethod::Ndt}) {
    ScanRegistration reg;
    const std::vector<ScanCloud> inputs{s.given[0], s.given[1]};
    reg.setInputScans(inputs);
    reg.setMethod(m);
    reg.setVoxelSize(0.1);
    RegistrationResult r;
    reg.compute(r);
    const ScanAlignment& a = r.scans[1];
    SCOPED_TRACE(registrationMethodName(m));
    std::printf("[ measured ] %s b: converged %d (%s), position error %.4f m, angle error %.4f deg, fitness %.3g, "
                "inliers %.3f, observability %.3f, iterations %d, %.3f s\n",
                registrationMethodName(m), a.converged ? 1 : 0, a.reason.c_str(),
                positionError(toPose(a.found * toIsometry(a.initial)), s.truth[1].pose),
                angleBetweenDeg(toPose(a.found * toIsometry(a.initial)).orientation, s.truth[1].pose.orientation),
                a.fitness, a.inlierFraction, a.observability, a.iterations, a.seconds);
    if (a.converged) {
      EXPECT_LT(positionError(a.corrected, s.truth[1].pose), 0.03);
      EXPECT_LT(angleBetweenDeg(a.corrected.orientation, s.truth[1].pose.orientation), 0.3);
    } else {
      EXPECT_FALSE(a.reason.empty());
      EXPECT_TRUE(a.correction.isApprox(Eigen::Isometry3d::Identity()));
    }
  }
}


/// Two corridor scans 2 m apart whose second pose is given 2 m further along (total 4 m off):
/// the walls, floor and ceiling fit whatever the position along the corridor.
TEST(ScanRegistration, SlidingAlongAFeaturelessCorridorIsNotConverged) {
  const auto scene = test::sceneOf(test::kCorridorScript);
  const ScannerModel scanner = test::coarseScanner(6.0);  // the corridor's ends stay out of range
  const Pose a = Pose::fromYawPitchRoll({18, 1.2, 1.4}, 0, 0, 0), b = Pose::fromYawPitchRoll({20, 1.2, 1.4}, 0, 0, 0);
  ScanCloud sa = scanCloudFrom(test::simulate(scene, scanner, "a", a));
  ScanCloud sb = scanCloudFrom(test::simulate(scene, scanner, "b", b));
  Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
  off.translation() = Eigen::Vector3d(2.0, 0, 0);
  applyCorrection(sb, off);
  ScanRegistration reg;
  const std::vector<ScanCloud> inputs{sa, sb};
  reg.setInputScans(inputs);
  reg.setVoxelSize(0.1);
  RegistrationResult r;
  reg.compute(r);
  const ScanAlignment& s = r.scans[1];
  std::printf("[ measured ] corridor: pcl converged %d, found shift %.3f m, fitness %.3g, inliers %.3f, observability %.4f, "
              "weakest (%.2f %.2f %.2f | %.2f %.2f %.2f)\n  reason: %s\n",
              s.pclConverged ? 1 : 0, s.shiftM, s.fitness, s.inlierFraction, s.observability, s.weakestMotion[0],
              s.weakestMotion[1], s.weakestMotion[2], s.weakestMotion[3], s.weakestMotion[4], s.weakestMotion[5],
              s.reason.c_str());
  EXPECT_FALSE(s.converged);
  EXPECT_FALSE(r.allConverged());
  // The fit itself is good (the 19% outliers are the 2 m of B's corridor beyond A's range): only
  // the observability test can tell.
  EXPECT_GT(s.inlierFraction, 0.75);
  EXPECT_LT(s.fitness, reg.maxFitness());
  EXPECT_LT(s.observability, reg.minObservability());
  EXPECT_GT(std::abs(s.weakestMotion[0]), 0.9);  // the weak motion is a translation along x
  EXPECT_NE(s.reason.find("translation along (1.00, 0.00, 0.00)"), std::string::npos) << s.reason;
  // Not converged: the pose stays as given.
  EXPECT_TRUE(s.correction.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(s.corrected.position, sb.pose.position);
}

TEST(ScanRegistration, ScansWithoutOverlapAreNotConverged) {
  const RoomScans& rs = roomScans();
  ScanCloud far = rs.given[1];
  Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
  off.translation() = Eigen::Vector3d(30, -20, 0);
  applyCorrection(far, off);
  for (const auto m : {RegistrationMethod::Icp, RegistrationMethod::Gicp, RegistrationMethod::Ndt}) {
    SCOPED_TRACE(registrationMethodName(m));
    ScanRegistration reg;
    const std::vector<ScanCloud> inputs{rs.given[0], far};
    reg.setInputScans(inputs);
    reg.setMethod(m);
    reg.setVoxelSize(0.1);
    RegistrationResult r;
    reg.compute(r);
    const ScanAlignment& s = r.scans[1];
    EXPECT_FALSE(s.converged);
    EXPECT_EQ(s.inlierFraction, 0.0);
    EXPECT_TRUE(std::isnan(s.fitness));
    EXPECT_NE(s.reason.find("inlier fraction 0.000"), std::string::npos) << s.reason;
    EXPECT_EQ(s.corrected.position, far.pose.position);
  }
}

TEST(ScanRegistration, UsingUpTheIterationsIsNotConvergence) {
  const RoomScans& rs = roomScans();
  ScanRegistration reg;
  const std::vector<ScanCloud> inputs{rs.given[0], rs.given[1]};
  reg.setInputScans(inputs);
  reg.setVoxelSize(0.1);
  reg.setMaxIterations(1);
  RegistrationResult r;
  reg.compute(r);
  const ScanAlignment& s = r.scans[1];
  EXPECT_EQ(s.iterations, 1);
  EXPECT_TRUE(s.pclConverged);  // PCL's GICP says "converged" when it runs out of iterations ...
  EXPECT_FALSE(s.converged);    // ... we do not.
  EXPECT_NE(s.reason.find("used all 1 iterations"), std::string::npos) << s.reason;
}

TEST(ScanRegistration, AnEmptyScanIsReportedNotThrown) {
  const RoomScans& rs = roomScans();
  ScanCloud empty;
  empty.name = "empty";
  ScanRegistration reg;
  const std::vector<ScanCloud> inputs{rs.given[0], empty};
  reg.setInputScans(inputs);
  reg.setVoxelSize(0.1);
  RegistrationResult r;
  reg.compute(r);
  EXPECT_FALSE(r.scans[1].converged);
  EXPECT_NE(r.scans[1].reason.find("too few points"), std::string::npos) << r.scans[1].reason;
  EXPECT_TRUE(r.scans[0].converged);
}

TEST(ScanRegistration, RepeatedRunsGiveIdenticalPoses) {
  const RoomScans& rs = roomScans();
  for (const auto m : {RegistrationMethod::Icp, RegistrationMethod::Gicp, RegistrationMethod::Ndt}) {
    SCOPED_TRACE(registrationMethodName(m));
    ScanRegistration reg;
    const std::vector<ScanCloud> inputs{rs.given[0], rs.given[1]};
    reg.setInputScans(inputs);
    reg.setMethod(m);
    reg.setVoxelSize(0.2);
    RegistrationResult r1, r2;
    reg.compute(r1);
    reg.compute(r2);
    EXPECT_EQ(r1.scans[1].found.matrix(), r2.scans[1].found.matrix());
    EXPECT_EQ(r1.scans[1].iterations, r2.scans[1].iterations);
    EXPECT_EQ(r1.scans[1].converged, r2.scans[1].converged);
  }
}

TEST(ScanRegistration, AChosenReferenceStaysAndTheOthersFollowIt) {
  // With the perturbed scan B as the reference, A is moved into B's (wrong) frame: the relative
  // pose A^-1 B is the true one either way.
  const RoomScans& rs = roomScans();
  ScanRegistration reg;
  const std::vector<ScanCloud> inputs{rs.given[0], rs.given[1]};
  reg.setInputScans(inputs);
  reg.setReference(1);
  RegistrationResult r;
  reg.compute(r);
  ASSERT_TRUE(r.allConverged()) << r.scans[0].reason;
  EXPECT_EQ(r.reference, 1u);
  EXPECT_TRUE(r.scans[1].reference);
  EXPECT_FALSE(r.scans[0].reference);
  EXPECT_EQ(r.scans[1].corrected.position, rs.given[1].pose.position);
  const Eigen::Isometry3d truth = toIsometry(rs.truth[0].pose).inverse() * toIsometry(rs.truth[1].pose);
  const Eigen::Isometry3d found = toIsometry(r.scans[0].corrected).inverse() * toIsometry(r.scans[1].corrected);
  EXPECT_LT((found.translation() - truth.translation()).norm(), 0.02);
  EXPECT_LT(Eigen::AngleAxisd(found.linear().transpose() * truth.linear()).angle() * 180 / 3.14159265358979323846, 0.2);
  // A was moved by the inverse of B's error (about 0.3 m at A's scanner is not implied: the error
  // turns about B's scanner), so its correction is about 5 degrees.
  EXPECT_NEAR(r.scans[0].rotationDeg, 5.0, 0.2);
}

TEST(ScanRegistration, RealCorridorScansConvergeWithOdometrySizedCorrections) {
  const std::string dir = VOXNAV_SOURCE_DIR "/../shared/data/scans/3dtk";
  if (!std::filesystem::exists(dir + "/scan000.3d")) GTEST_SKIP() << "no 3DTK scans at " << dir;
  ScanRegistration reg;
  const std::vector<ScanCloud> inputs = io::readThreeDtkDirectory(dir);
  reg.setInputScans(inputs);
  ASSERT_EQ(reg.scans().size(), 3u);
  RegistrationResult r;
  reg.compute(r);
  for (std::size_t i = 1; i < 3; ++i) {
    const ScanAlignment& a = r.scans[i];
    SCOPED_TRACE(a.name);
    std::printf("[ measured ] 3dtk %s: shift %.3f m, rotation %.2f deg, fitness %.4f -> %.4f m^2, plane RMS %.4f -> %.4f m, "
                "inliers %.3f, observability %.3f, iterations %d, %.2f s\n",
                a.name.c_str(), a.shiftM, a.rotationDeg, a.initialFitness, a.fitness, a.initialPlaneRms, a.planeRms,
                a.inlierFraction, a.observability, a.iterations, a.seconds);
    EXPECT_TRUE(a.converged) << a.reason;
    // The poses are odometry-grade and already fit to within the scanner's noise (docs/scans.md):
    // the corrections are centimetres and tenths of a degree, and the fit stays as good (the RMS
    // figures barely move, docs/registration.md).
    EXPECT_LT(a.shiftM, 0.1);
    EXPECT_LT(a.rotationDeg, 1.0);
    EXPECT_LT(a.planeRms, a.initialPlaneRms + 0.002);
  }
  // From 0.3 m and 5 degrees off, GICP comes back to where it went from the odometry pose
  // (measured: within 1.0 cm and 0.14 degrees; ICP 0.1 cm / 0.04, NDT 4 cm / 0.46, docs/registration.md).
  ScanCloud moved = reg.scans()[1];
  applyCorrection(moved, test::poseError(moved.pose, {1, -0.7, 0.3}, {0.1, 0.2, 1}));
  ScanRegistration again;
  const std::vector<ScanCloud> againInputs{reg.scans()[0], moved};
  again.setInputScans(againInputs);
  RegistrationResult r2;
  again.compute(r2);
  const ScanAlignment& b = r2.scans[1];
  EXPECT_TRUE(b.converged) << b.reason;
  EXPECT_LT((b.corrected.position - r.scans[1].corrected.position).norm(), 0.02);
  EXPECT_LT(angleBetweenDeg(b.corrected.orientation, r.scans[1].corrected.orientation), 0.3);
}

TEST(ScanRegistration, MisuseThrowsNamingTheClass) {
  ScanRegistration reg;
  RegistrationResult r;
  auto message = [](const auto& f) {
    try {
      f();
    } catch (const std::logic_error& e) {  // std::invalid_argument for parameters
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message([&] { reg.compute(r); }), "ScanRegistration: no input scans; call setInputScans() first");
  const std::vector<ScanCloud> one(1);
  reg.setInputScans(one);
  reg.setReference(3);
  EXPECT_EQ(message([&] { reg.compute(r); }),
            "ScanRegistration: parameter 'reference' (index 3) is out of range for 1 scans");
  reg.setReference(0);
  // Setters only store; compute() refuses the value, naming the class and the parameter.
  auto refused = [&](const auto& set) {
    ScanRegistration bad;
    bad.setInputScans(one);
    set(bad);
    RegistrationResult out;
    try {
      bad.compute(out);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double v : {0.0, -0.05, nan, std::numeric_limits<double>::infinity()}) {
    EXPECT_NE(refused([&](ScanRegistration& x) { x.setVoxelSize(v); }).find("ScanRegistration: parameter 'voxelSize'"),
              std::string::npos);
    EXPECT_NE(refused([&](ScanRegistration& x) { x.setMaxCorrespondenceDistance(v); })
                  .find("ScanRegistration: parameter 'maxCorrespondenceDistance'"),
              std::string::npos);
    EXPECT_NE(refused([&](ScanRegistration& x) { x.setInlierDistance(v); }).find("ScanRegistration: parameter 'inlierDistance'"),
              std::string::npos);
    EXPECT_NE(refused([&](ScanRegistration& x) { x.setMaxFitness(v); }).find("ScanRegistration: parameter 'maxFitness'"),
              std::string::npos);
    EXPECT_NE(refused([&](ScanRegistration& x) { x.setNdtResolution(v); }).find("ScanRegistration: parameter 'ndtResolution'"),
              std::string::npos);
    EXPECT_NE(refused([&](ScanRegistration& x) { x.setConvergenceThresholds(v, 0.1); })
                  .find("ScanRegistration: parameter 'convergenceThresholds'"),
              std::string::npos);
    EXPECT_NE(refused([&](ScanRegistration& x) { x.setConvergenceThresholds(0.001, v); })
                  .find("ScanRegistration: parameter 'convergenceThresholds'"),
              std::string::npos);
  }
  EXPECT_NE(refused([](ScanRegistration& x) { x.setMaxIterations(0); }).find("ScanRegistration: parameter 'maxIterations'"),
            std::string::npos);
  EXPECT_NE(refused([](ScanRegistration& x) { x.setMinInlierFraction(1.5); })
                .find("ScanRegistration: parameter 'minInlierFraction' must lie in [0, 1], got 1.5"),
            std::string::npos);
  EXPECT_NE(refused([&](ScanRegistration& x) { x.setMinInlierFraction(nan); }).find("ScanRegistration: parameter 'minInlierFraction'"),
            std::string::npos);
  EXPECT_NE(refused([](ScanRegistration& x) { x.setMinObservability(-1); }).find("ScanRegistration: parameter 'minObservability'"),
            std::string::npos);
  // The defaults that follow the voxel size.
  reg.setVoxelSize(0.1);
  EXPECT_DOUBLE_EQ(reg.inlierDistance(), 0.3);
  EXPECT_DOUBLE_EQ(reg.maxFitness(), 0.02);
  reg.setInlierDistance(0.2);
  reg.setMaxFitness(0.01);
  EXPECT_DOUBLE_EQ(reg.inlierDistance(), 0.2);
  EXPECT_DOUBLE_EQ(reg.maxFitness(), 0.01);
}

TEST(ScanRegistration, BadParameterNamesClassAndParameter) {
  const std::vector<ScanCloud> scans(2);
  ScanRegistration reg;
  reg.setInputScans(scans);
  reg.setVoxelSize(-0.05);
  RegistrationResult r;
  try {
    reg.compute(r);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ScanRegistration: parameter 'voxelSize' must be a positive number of metres, got -0.05");
  }
}

TEST(RegistrationMethod, NamesRoundTripAndUnknownNamesThrow) {
  for (const auto m : {RegistrationMethod::Icp, RegistrationMethod::Gicp, RegistrationMethod::Ndt}) {
    EXPECT_EQ(parseRegistrationMethod(registrationMethodName(m)), m);
  }
  EXPECT_EQ(parseRegistrationMethod("GICP"), RegistrationMethod::Gicp);
  EXPECT_THROW((void)parseRegistrationMethod("sac-ia"), std::invalid_argument);
}

TEST(ApplyCorrection, MovesPointsMissesAndPoseTogether) {
  ScanCloud s;
  s.pose = Pose::fromYawPitchRoll({1, 2, 1.5}, 30, 0, 0);
  s.points = {Eigen::Vector3f(2, 2, 1.5), Eigen::Vector3f(1, 3, 0)};
  s.misses = {Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(1, 0, 0)};
  // A quarter turn about z through the origin, then 1 m up.
  Eigen::Isometry3d c = Eigen::Isometry3d::Identity();
  c.linear() = Eigen::AngleAxisd(3.14159265358979323846 / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.translation() = Eigen::Vector3d(0, 0, 1);
  ScanCloud m = s;
  applyCorrection(m, c);
  EXPECT_TRUE(m.points[0].isApprox(Eigen::Vector3f(-2, 2, 2.5), 1e-6f));
  EXPECT_TRUE(m.points[1].isApprox(Eigen::Vector3f(-3, 1, 1), 1e-6f));
  EXPECT_TRUE(m.misses[0].isApprox(Eigen::Vector3f(0, 0, 1), 1e-6f));
  EXPECT_TRUE(m.misses[1].isApprox(Eigen::Vector3f(0, 1, 0), 1e-6f));
  EXPECT_TRUE(m.pose.position.isApprox(Eigen::Vector3d(-2, 1, 2.5), 1e-12));
  EXPECT_NEAR(angleBetweenDeg(m.pose.orientation, Pose::fromYawPitchRoll({0, 0, 0}, 120, 0, 0).orientation), 0.0, 1e-9);
  // The point seen at scanner coordinates q stays at q: the pose and the points moved together.
  const Eigen::Vector3d q = toIsometry(s.pose).inverse() * s.points[0].cast<double>();
  EXPECT_TRUE((toIsometry(m.pose).inverse() * m.points[0].cast<double>()).isApprox(q, 1e-6));
  // And back.
  applyCorrection(m, c.inverse());
  EXPECT_TRUE(m.points[1].isApprox(s.points[1], 1e-6f));
  EXPECT_TRUE(m.pose.position.isApprox(s.pose.position, 1e-12));
}

TEST(VoxelDownsample, OnePointPerOccupiedVoxelAtTheCentroid) {
  const PointSet pts = {Eigen::Vector3f(0.01f, 0.01f, 0.01f), Eigen::Vector3f(0.03f, 0.01f, 0.01f),
                        Eigen::Vector3f(0.07f, 0.0f, 0.0f), Eigen::Vector3f(-0.01f, 0.0f, 0.0f),
                        Eigen::Vector3f(NAN, 0, 0)};
  const PointSet d = voxelDownsample(pts, 0.05);
  ASSERT_EQ(d.size(), 3u);  // voxels (0,0,0), (1,0,0), (-1,0,0); the NaN point is skipped
  EXPECT_TRUE(d[0].isApprox(Eigen::Vector3f(0.02f, 0.01f, 0.01f)));
  EXPECT_TRUE(d[1].isApprox(Eigen::Vector3f(0.07f, 0.0f, 0.0f)));
  EXPECT_TRUE(d[2].isApprox(Eigen::Vector3f(-0.01f, 0.0f, 0.0f)));
  EXPECT_THROW((void)voxelDownsample(pts, 0.0), std::invalid_argument);
  // Against a plain reference on random points: the number of distinct floor(p / s) triples.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  PointSet cloud(5000);
  for (auto& p : cloud) p = Eigen::Vector3f(u(rng), u(rng), u(rng) * 0.1f);
  std::set<std::tuple<int, int, int>> cells;
  for (const auto& p : cloud) {
    cells.emplace(static_cast<int>(std::floor(static_cast<double>(p.x()) / 0.2)),
                  static_cast<int>(std::floor(static_cast<double>(p.y()) / 0.2)),
                  static_cast<int>(std::floor(static_cast<double>(p.z()) / 0.2)));
  }
  EXPECT_EQ(voxelDownsample(cloud, 0.2).size(), cells.size());
}

}  // namespace
}  // namespace voxnav
