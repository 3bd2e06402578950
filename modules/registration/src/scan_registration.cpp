// ScanRegistration: scans with approximate poses brought onto each other.
//
// What: given scans whose points are in the world through approximate poses (odometry, a
// hand-placed station, a total station with a poor orientation), find for every scan but the
// reference a rigid world-frame correction C such that C * p puts its points onto the surfaces the
// other scans saw; the corrected pose is C * pose.
//
// How: the reference scan is fixed. The others, in input order, are each registered against the
// union of the scans registered so far, so a scan that sees only part of what the first one saw
// can still lean on a later one. Every cloud is first reduced to one point per occupied voxel (the
// centroid; voxelDownsample, voxels of `voxelSize` aligned to the world origin), which makes the
// density even (near ranges are sampled far more densely than far ones) and the cost bounded;
// the union is re-downsampled after each scan joins it. All coordinates are shifted by the
// reference scan's position before they become PCL's floats, so large world coordinates keep
// their precision. The initial guess is the pose the scan came with, i.e. the identity
// correction. Then one of PCL's methods:
//  - ICP (Besl & McKay 1992, "A method for registration of 3-D shapes", IEEE PAMI 14(2)):
//    nearest-neighbour correspondences within the max correspondence distance, closed-form SVD
//    point-to-point step, repeated;
//  - GICP (Segal, Haehnel & Thrun 2009, "Generalized-ICP", RSS): each point carries the
//    covariance of its 20 nearest neighbours flattened to a plane (eigenvalues 1, 1, epsilon);
//    the step minimises the Mahalanobis distance with the combined covariances R C_s R^T + C_t
//    (BFGS), which is plane-to-plane ICP: points may slide along common surfaces, so it
//    converges from farther and more precisely on the planar, evenly sampled surfaces of
//    buildings;
//  - NDT (Biber & Strasser 2003; Magnusson 2009, "The three-dimensional normal-distributions
//    transform", PhD thesis, Orebro): the target becomes a grid of Gaussians (cells of
//    `ndtResolution`), the source points' likelihood is maximised by Newton steps with a
//    More-Thuente line search.
// Afterwards the result is judged on our side, because PCL's own flag is too generous: all three
// PCL methods set hasConverged() also when they simply ran out of iterations, and a perfect fit of
// a corridor scan slid one metre along the corridor is still a perfect fit. So:
//  1. PCL must have stopped by its step criterion (ICP's convergence state TRANSFORM / ABS_MSE /
//     REL_MSE; GICP and NDT: converged with fewer iterations than the budget);
//  2. inliers = source points whose nearest target point lies within the inlier distance (3
//     voxels by default); fitness = their mean squared distance (m^2) = PCL's
//     getFitnessScore(d*d) (PCL compares its argument with squared distances); RMS = its square
//     root; inlier fraction = inliers / source points; fitness and inlier fraction must pass
//     their thresholds;
//  3. observability (the degeneracy test of Zhang, Kaess & Singh 2016, "On degeneracy of
//     optimization-based state estimation problems", ICRA, applied to the point-to-plane
//     linearisation): with the target normal n_i at each inlier's match (PCA of its 20 nearest
//     target points, used only where they are planar and spread in two directions), the rows J_i = [n_i^T, ((p_i - c) x n_i)^T / L] (c: the inliers' centroid, L:
//     their RMS distance from it, so rotations are measured as displacements at the scale of the
//     scan) give the information matrix H = (1/n) sum J_i^T J_i. A motion along an eigenvector
//     with a small eigenvalue barely changes any point-to-plane distance: that part of the pose is
//     not determined by the data, whatever the fitness says. The smallest eigenvalue must reach
//     minObservability (it is ~1/3 in a closed box room, ~0 in a featureless corridor).
// A scan that fails keeps its pose and stays out of the union.
//
// Cost, with n source and m target points after downsampling (a few tens of thousands for a room
// at 5 cm): downsampling O(N) expected (hash map) for the N raw points; a k-d tree on the target
// O(m log m); per iteration ICP O(n log m), GICP O(n log m) plus up to 20 BFGS steps of O(n) (and
// once O((n + m) k log) for the covariances), NDT O(n) per line-search evaluation; the judgement
// two more O(n log m) passes (before and after) plus O(inliers * 20 log m) for the normals. Memory O(N + m). Measured
// times are in docs/registration.md.

#include <voxnav/registration/scan_registration.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <Eigen/Eigenvalues>

#include <pcl/kdtree/kdtree_flann.h>

#include "pcl_alignment.h"

namespace voxnav {

namespace {

using PointT = detail::PclPoint;
using Cloud = detail::PclCloud;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
/// GICP estimates each point's covariance from 20 neighbours; fewer points than this in either
/// cloud make no registration.
constexpr std::size_t kMinPoints = 30;
/// Neighbours for the target normals of the observability test.
constexpr int kNormalNeighbours = 20;
/// A neighbourhood is planar when its smallest covariance eigenvalue is at most this fraction of
/// the middle one (2 mm of noise on a 10 cm patch: ~0.002; a right-angled edge: ~0.3-1).
constexpr double kPlanarity = 0.05;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

Cloud::Ptr toCloud(const PointSet& points, const Eigen::Vector3d& offset) {
  auto c = std::make_shared<Cloud>();
  c->reserve(points.size());
  for (const auto& p : points) {
    const Eigen::Vector3d q = p.cast<double>() - offset;
    c->push_back(PointT(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())));
  }
  c->width = static_cast<std::uint32_t>(c->size());
  c->height = 1;
  c->is_dense = true;
  return c;
}

using detail::PclOutcome;
using Params = detail::PclParams;

PclOutcome runPcl(const Params& p, const Cloud::Ptr& source, const Cloud::Ptr& target) {
  PclOutcome out;
  switch (p.method) {
    case RegistrationMethod::Icp: out = detail::alignIcp(p, source, target); break;
    case RegistrationMethod::Gicp: out = detail::alignGicp(p, source, target); break;
    case RegistrationMethod::Ndt: out = detail::alignNdt(p, source, target); break;
  }
  if (!out.transform.allFinite()) {
    out.transform.setIdentity();
    out.byCriterion = false;
    out.failure = "PCL returned a non-finite transform";
  }
  return out;
}

/// Inliers, fitness and observability of `source` moved by `t` against `target` (shifted frame).
struct Judgement {
  double fitness = std::numeric_limits<double>::quiet_NaN();
  double inlierFraction = 0.0;
  double observability = 0.0;
  double planeRms = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix<double, 6, 1> weakest = Eigen::Matrix<double, 6, 1>::Zero();
};

Judgement judge(const Cloud& source, const Cloud::Ptr& target, const Eigen::Matrix4f& t, double inlierDistance,
                double voxelSize) {
  Judgement j;
  const double minSpread2 = 0.0625 * voxelSize * voxelSize;
  pcl::KdTreeFLANN<PointT> tree;
  tree.setInputCloud(target);
  const double r2 = inlierDistance * inlierDistance;
  pcl::Indices idx(1);
  std::vector<float> d2(1);
  std::vector<Eigen::Vector3d> points;
  std::vector<int> matches;
  double sum = 0.0;
  const Eigen::Affine3f a(t);
  for (const PointT& s : source) {
    const Eigen::Vector3f q = a * s.getVector3fMap();
    if (tree.nearestKSearch(PointT(q.x(), q.y(), q.z()), 1, idx, d2) < 1) continue;
    if (static_cast<double>(d2[0]) <= r2) {
      sum += static_cast<double>(d2[0]);
      points.push_back(q.cast<double>());
      matches.push_back(idx[0]);
    }
  }
  if (points.empty()) return j;
  j.fitness = sum / static_cast<double>(points.size());
  j.inlierFraction = static_cast<double>(points.size()) / static_cast<double>(source.size());

  // Target normals at the matches (PCA of the nearest neighbours), memoised per target point.
  std::unordered_map<int, Eigen::Vector3d> normals;
  pcl::Indices nIdx(kNormalNeighbours);
  std::vector<float> nD2(kNormalNeighbours);
  auto normalAt = [&](int m) -> const Eigen::Vector3d& {
    auto it = normals.find(m);
    if (it != normals.end()) return it->second;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    const int k = tree.nearestKSearch((*target)[static_cast<std::size_t>(m)], kNormalNeighbours, nIdx, nD2);
    if (k >= 3) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int i = 0; i < k; ++i) mean += (*target)[static_cast<std::size_t>(nIdx[static_cast<std::size_t>(i)])].getVector3fMap().cast<double>();
      mean /= k;
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (int i = 0; i < k; ++i) {
        const Eigen::Vector3d d =
            (*target)[static_cast<std::size_t>(nIdx[static_cast<std::size_t>(i)])].getVector3fMap().cast<double>() - mean;
        cov += d * d.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
      // Only planar neighbourhoods give a normal: at an edge or corner the smallest principal
      // direction is ambiguous and may point anywhere (along a corridor's floor-wall edge, too).
      // Nor does a line of points (a far scan line at grazing incidence), whose noise decides
      // its "normal": the patch must also extend a quarter voxel in its second direction.
      if (es.info() == Eigen::Success && es.eigenvalues()(0) <= kPlanarity * es.eigenvalues()(1) &&
          es.eigenvalues()(1) / k >= minSpread2) {
        n = es.eigenvectors().col(0);  // smallest eigenvalue first
      }
    }
    return normals.emplace(m, n).first->second;
  };
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  c /= static_cast<double>(points.size());
  double l2 = 0.0;
  for (const auto& p : points) l2 += (p - c).squaredNorm();
  const double L = std::sqrt(l2 / static_cast<double>(points.size()));
  if (points.size() < 6 || !(L > 0.0)) return j;
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  std::size_t used = 0;
  double plane2 = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& n = normalAt(matches[i]);
    if (n.isZero()) continue;
    const double dn = n.dot(points[i] - (*target)[static_cast<std::size_t>(matches[i])].getVector3fMap().cast<double>());
    plane2 += dn * dn;
    Eigen::Matrix<double, 6, 1> row;
    row.head<3>() = n;
    row.tail<3>() = (points[i] - c).cross(n) / L;
    H.selfadjointView<Eigen::Lower>().rankUpdate(row);
    ++used;
  }
  if (used > 0) j.planeRms = std::sqrt(plane2 / static_cast<double>(used));
  if (used < 6) return j;
  H = H.selfadjointView<Eigen::Lower>();
  H /= static_cast<double>(used);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(H);
  if (es.info() != Eigen::Success) return j;
  j.observability = std::max(0.0, es.eigenvalues()(0));
  j.weakest = es.eigenvectors().col(0);
  return j;
}

/// "translation along (x, y, z)" or "rotation about (x, y, z)" for the weakest motion.
std::string describeMotion(const Eigen::Matrix<double, 6, 1>& m) {
  const bool translation = m.head<3>().norm() >= m.tail<3>().norm();
  Eigen::Vector3d v = translation ? m.head<3>() : m.tail<3>();
  if (v.norm() > 0) v.normalize();
  // Show the direction with its largest component positive.
  Eigen::Index k = 0;
  v.cwiseAbs().maxCoeff(&k);
  if (v[k] < 0) v = -v;
  return std::string(translation ? "translation along (" : "rotation about (") + fmt("%.2f", v.x()) + ", " +
         fmt("%.2f", v.y()) + ", " + fmt("%.2f", v.z()) + ")";
}

}  // namespace

const char* registrationMethodName(RegistrationMethod m) {
  switch (m) {
    case RegistrationMethod::Icp: return "icp";
    case RegistrationMethod::Gicp: return "gicp";
    case RegistrationMethod::Ndt: return "ndt";
  }
  return "?";
}

RegistrationMethod parseRegistrationMethod(const std::string& name) {
  std::string s = name;
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (s == "icp") return RegistrationMethod::Icp;
  if (s == "gicp") return RegistrationMethod::Gicp;
  if (s == "ndt") return RegistrationMethod::Ndt;
  throw std::invalid_argument("unknown registration method '" + name + "' (expected icp, gicp or ndt)");
}

bool RegistrationResult::allConverged() const { return convergedCount() == scans.size(); }

std::size_t RegistrationResult::convergedCount() const {
  return static_cast<std::size_t>(std::count_if(scans.begin(), scans.end(), [](const ScanAlignment& s) { return s.converged; }));
}

void ScanRegistration::compute(RegistrationResult& result) const {
  validate();
  const std::vector<ScanCloud>& input = *scans_;
  const auto start = std::chrono::steady_clock::now();
  const auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  result = RegistrationResult{};
  result.method = method_;
  result.reference = reference_;
  result.scans.resize(input.size());
  const Params params{method_, maxDistance_, maxIterations_, epsTranslation_, epsRotationDeg_ * kDeg, ndtResolution_};
  const double inlierD = inlierDistance(), fitMax = maxFitness();

  const Eigen::Vector3d offset = input[reference_].pose.position;
  const Eigen::Translation3d toShifted(-offset), fromShifted(offset);

  for (std::size_t i = 0; i < input.size(); ++i) {
    ScanAlignment& a = result.scans[i];
    a.name = input[i].name;
    a.initial = input[i].pose;
    a.corrected = input[i].pose;
  }
  // The union of the registered scans, downsampled, in world coordinates.
  const auto t0 = std::chrono::steady_clock::now();
  PointSet unionPoints = voxelDownsample(input[reference_].points, voxelSize_);
  {
    ScanAlignment& r = result.scans[reference_];
    r.reference = true;
    r.converged = true;
    r.pclConverged = true;
    r.sourcePoints = unionPoints.size();
    r.seconds = since(t0);
  }

  for (std::size_t i = 0; i < input.size(); ++i) {
    if (i == reference_) continue;
    const auto ts = std::chrono::steady_clock::now();
    ScanAlignment& a = result.scans[i];
    const PointSet source = voxelDownsample(input[i].points, voxelSize_);
    a.sourcePoints = source.size();
    a.targetPoints = unionPoints.size();
    if (source.size() < kMinPoints || unionPoints.size() < kMinPoints) {
      a.reason = "too few points after downsampling (" + std::to_string(source.size()) + " in the scan, " +
                 std::to_string(unionPoints.size()) + " in the registered union; at least " +
                 std::to_string(kMinPoints) + " each)";
      a.seconds = since(ts);
      continue;
    }
    const Cloud::Ptr src = toCloud(source, offset);
    const Cloud::Ptr tgt = toCloud(unionPoints, offset);
    const PclOutcome run = runPcl(params, src, tgt);
    a.iterations = run.iterations;
    a.pclConverged = run.pclConverged;

    Eigen::Isometry3d shifted = Eigen::Isometry3d::Identity();
    {
      const Eigen::Matrix4d m = run.transform.cast<double>();
      // Re-orthonormalise the float rotation.
      const Eigen::Quaterniond q(Eigen::Matrix3d(m.topLeftCorner<3, 3>()));
      shifted.linear() = q.normalized().toRotationMatrix();
      shifted.translation() = m.topRightCorner<3, 1>();
    }
    a.found = fromShifted * shifted * toShifted;
    const Eigen::Vector3d movedPosition = a.found * a.initial.position;
    a.shiftM = (movedPosition - a.initial.position).norm();
    a.rotationDeg = Eigen::AngleAxisd(a.found.linear()).angle() / kDeg;

    const Judgement before = judge(*src, tgt, Eigen::Matrix4f::Identity(), inlierD, voxelSize_);
    a.initialFitness = before.fitness;
    a.initialPlaneRms = before.planeRms;
    const Judgement j = judge(*src, tgt, run.transform, inlierD, voxelSize_);
    a.fitness = j.fitness;
    a.rms = std::sqrt(j.fitness);
    a.inlierFraction = j.inlierFraction;
    a.observability = j.observability;
    a.planeRms = j.planeRms;
    a.weakestMotion = j.weakest;

    std::vector<std::string> why;
    if (!run.byCriterion) why.push_back(run.failure);
    if (j.inlierFraction < minInliers_) {
      why.push_back("inlier fraction " + fmt("%.3f", j.inlierFraction) + " below " + fmt("%.3f", minInliers_) +
                    " (points within " + fmt("%.3g", inlierD) + " m of the registered scans)");
    }
    if (!(j.fitness <= fitMax)) {
      why.push_back(std::isnan(j.fitness) ? std::string("no inliers")
                                          : "fitness " + fmt("%.3g", j.fitness) + " m^2 above " + fmt("%.3g", fitMax) +
                                                " m^2 (RMS " + fmt("%.3f", a.rms) + " m)");
    }
    if (j.observability < minObservability_) {
      why.push_back("pose not determined by the overlap: observability " + fmt("%.4f", j.observability) + " below " +
                    fmt("%.4f", minObservability_) + ", weakest along " + describeMotion(j.weakest));
    }
    a.converged = why.empty();
    for (std::size_t k = 0; k < why.size(); ++k) a.reason += (k ? "; " : "") + why[k];
    if (a.converged) {
      a.correction = a.found;
      a.corrected = toPose(a.found * toIsometry(a.initial));
      PointSet moved = unionPoints;
      moved.reserve(unionPoints.size() + source.size());
      for (const auto& p : source) moved.push_back((a.found * p.cast<double>()).cast<float>());
      unionPoints = voxelDownsample(moved, voxelSize_);
    }
    a.seconds = since(ts);
  }
  result.seconds = since(start);
}

void applyCorrection(ScanCloud& scan, const Eigen::Isometry3d& correction) {
  const Eigen::Matrix3d r = correction.linear();
  for (auto& p : scan.points) p = (correction * p.cast<double>()).cast<float>();
  for (auto& d : scan.misses) d = (r * d.cast<double>()).normalized().cast<float>();
  scan.pose = toPose(correction * toIsometry(scan.pose));
}

Eigen::Isometry3d toIsometry(const Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = pose.orientation.normalized().toRotationMatrix();
  t.translation() = pose.position;
  return t;
}

Pose toPose(const Eigen::Isometry3d& t) {
  Pose p;
  p.position = t.translation();
  p.orientation = Eigen::Quaterniond(t.linear()).normalized();
  return p;
}

PointSet voxelDownsample(const PointSet& points, double voxelSize) {
  if (!(std::isfinite(voxelSize) && voxelSize > 0.0)) {
    throw std::invalid_argument("voxelDownsample: voxel size must be a positive number of metres, got " +
                                fmt("%g", voxelSize));
  }
  struct Sum {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    std::size_t n = 0;
  };
  std::unordered_map<std::uint64_t, std::size_t> slot;
  std::vector<Sum> sums;
  slot.reserve(points.size() / 4 + 16);
  const double inv = 1.0 / voxelSize;
  // 21 bits per axis: +-2^20 voxels, +-52 km at 5 cm. Points beyond would alias; they are
  // clamped onto the outermost voxels instead.
  constexpr std::int64_t kHalf = std::int64_t{1} << 20;
  auto key = [&](const Eigen::Vector3f& p) {
    std::uint64_t k = 0;
    for (int a = 0; a < 3; ++a) {
      const double f = std::floor(static_cast<double>(p[a]) * inv);
      const std::int64_t v = static_cast<std::int64_t>(std::clamp(f, -static_cast<double>(kHalf), static_cast<double>(kHalf - 1))) + kHalf;
      k = (k << 21) | static_cast<std::uint64_t>(v);
    }
    return k;
  };
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const auto [it, added] = slot.emplace(key(p), sums.size());
    if (added) sums.emplace_back();
    Sum& s = sums[it->second];
    s.s += p.cast<double>();
    ++s.n;
  }
  PointSet out;
  out.reserve(sums.size());
  for (const Sum& s : sums) out.push_back((s.s / static_cast<double>(s.n)).cast<float>());
  return out;
}

}  // namespace voxnav
