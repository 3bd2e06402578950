#pragma once
/// \file scan_registration.h
/// \brief ScanRegistration: scans with approximate poses aligned to each other (ICP, GICP or NDT,
///        through PCL; PCL stays inside the .cpp).
///
/// \code
///   voxnav::ScanRegistration reg;
///   reg.setInputScans(scans);                   // borrowed std::vector<ScanCloud> (or a shared_ptr to one)
///   reg.setMethod(voxnav::RegistrationMethod::Gicp);
///   voxnav::RegistrationResult result;
///   reg.compute(result);
///   for (std::size_t i = 0; i < scans.size(); ++i) applyCorrection(scans[i], result.scans[i].correction);
/// \endcode
///
/// The reference scan (scan 0 unless setReference) stays where it is. Every other scan, in input
/// order, is registered against the union of the scans registered before it (the reference
/// first), each downsampled to one point per voxel of `voxelSize`; the initial guess is the pose
/// the scan came with (its points are already in the world through that pose, so the guess is
/// the identity correction). A scan that does not converge keeps its pose and does not join the
/// union.
///
/// "Converged" is strict (docs/registration.md): PCL reported convergence by its step criteria
/// before using up the iteration budget (PCL itself also says "converged" when it merely ran out
/// of iterations; that counts as not converged here), the fitness (mean squared distance of the
/// inliers, m^2) is at most maxFitness, at least minInlierFraction of the scan's points have a
/// neighbour of the target within the inlier distance, and the alignment is observable: the
/// smallest eigenvalue of the mean point-to-plane information matrix (see `observability`) is at
/// least minObservability, so that no motion (sliding along a featureless corridor, turning about
/// the axis of a round hall) leaves the matched surfaces in place. A scan that fails any of these
/// says which in `reason`.

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <voxnav/core/operator.h>
#include <voxnav/core/point_set.h>
#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/sensor/scanner.h>

namespace voxnav {

enum class RegistrationMethod {
  Icp,   ///< point-to-point ICP (Besl & McKay 1992), pcl::IterativeClosestPoint
  Gicp,  ///< generalized ICP, plane-to-plane (Segal, Haehnel & Thrun 2009), pcl::GeneralizedIterativeClosestPoint
  Ndt,   ///< normal distributions transform (Magnusson 2009), pcl::NormalDistributionsTransform
};

/// "icp" / "gicp" / "ndt" and back (parse: case-insensitive; std::invalid_argument for other names).
[[nodiscard]] const char* registrationMethodName(RegistrationMethod m);
[[nodiscard]] RegistrationMethod parseRegistrationMethod(const std::string& name);

/// What registration found for one scan.
struct ScanAlignment {
  std::string name;
  bool reference = false;        ///< the fixed scan (converged, identity correction)
  Pose initial;                  ///< the pose the scan came with (scanner to world)
  Pose corrected;                ///< corrected = correction * initial; = initial when not converged
  /// World-frame rigid motion that moves the scan's points (as given) onto the others:
  /// p_corrected = correction * p. Identity when not converged.
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
  /// What PCL found, kept even when the scan is not converged (so a failure can be inspected).
  Eigen::Isometry3d found = Eigen::Isometry3d::Identity();
  double shiftM = 0.0;           ///< |corrected.position - initial.position| of `found` (m)
  double rotationDeg = 0.0;      ///< rotation angle of `found` (degrees)
  /// Mean squared distance from the scan's inlier points to their nearest target point (m^2)
  /// after `found`: PCL's getFitnessScore(inlierDistance). NaN without any inlier.
  double fitness = std::numeric_limits<double>::quiet_NaN();
  double rms = std::numeric_limits<double>::quiet_NaN();  ///< sqrt(fitness) (m)
  double inlierFraction = 0.0;   ///< inliers / scan points (downsampled)
  /// RMS point-to-plane distance of the inliers (m): along the target normal at the match, so,
  /// unlike the fitness, nearly independent of how densely the two clouds sample a surface.
  /// Reported, not tested. NaN without inliers.
  double planeRms = std::numeric_limits<double>::quiet_NaN();
  /// Smallest eigenvalue of (1/n) sum_i J_i^T J_i over the inliers, J_i = [n_i^T, ((p_i - c) x n_i)^T / L]
  /// (n_i: target normal at the match, c: inlier centroid, L: RMS distance of the inliers from c).
  /// Dimensionless in [0, ~2]: about 1/3 in a closed box room, near 0 when some motion is not
  /// constrained. 0 without enough inliers.
  double observability = 0.0;
  /// The least constrained motion (unit 6-vector: translation, rotation * L) when observability is low.
  Eigen::Matrix<double, 6, 1> weakestMotion = Eigen::Matrix<double, 6, 1>::Zero();
  /// Fitness and plane RMS of the scan as it came (identity correction), for comparison.
  double initialFitness = std::numeric_limits<double>::quiet_NaN();
  double initialPlaneRms = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;            ///< PCL's outer iterations
  bool pclConverged = false;     ///< PCL's hasConverged(), reported as it is
  bool converged = false;        ///< the strict verdict above
  std::string reason;            ///< why not converged (empty when converged)
  std::size_t sourcePoints = 0;  ///< the scan's points after downsampling
  std::size_t targetPoints = 0;  ///< the union's points after downsampling
  double seconds = 0.0;          ///< wall time of this scan's registration (downsampling included)
};

struct RegistrationResult {
  RegistrationMethod method = RegistrationMethod::Gicp;
  std::size_t reference = 0;
  std::vector<ScanAlignment> scans;  ///< in input order
  double seconds = 0.0;
  [[nodiscard]] bool allConverged() const;
  [[nodiscard]] std::size_t convergedCount() const;
};

/// Aligns scans with approximate poses (see the file comment); the operator (core/operator.h).
///
/// Defaults (measured on simulated rooms and the 3DTK corridor scans, docs/registration.md):
/// GICP, voxel 0.05 m, max correspondence distance 0.5 m, 100 iterations, translation epsilon
/// 1e-4 m and rotation epsilon 1e-3 degrees per iteration, inlier distance 3 voxels, max fitness
/// 2 voxel^2 (an RMS of 1.41 voxels), min inlier fraction 0.3, min observability 0.02, NDT resolution
/// 0.5 m. Setters only store; validate() (called by compute()) throws std::invalid_argument naming
/// ScanRegistration and the parameter for values out of range.
class ScanRegistration : public Operator {
 public:
  using Ptr = std::shared_ptr<ScanRegistration>;
  using ConstPtr = std::shared_ptr<const ScanRegistration>;
  using ScansConstPtr = std::shared_ptr<const std::vector<ScanCloud>>;

  /// The scans (shared; world points through their approximate poses).
  void setInputScans(ScansConstPtr scans) { scans_.share(std::move(scans)); }
  /// The scans, borrowed: the caller keeps them alive and unchanged until compute() returns.
  void setInputScans(const std::vector<ScanCloud>& scans) { scans_.borrow(scans); }
  void setInputScans(const std::vector<ScanCloud>&& scans) = delete;
  /// The input scans (empty without input).
  [[nodiscard]] const std::vector<ScanCloud>& scans() const;

  void setMethod(RegistrationMethod m) { method_ = m; }
  /// The index of the fixed scan (default 0; < the number of scans).
  void setReference(std::size_t index) { reference_ = index; }
  /// Downsampling voxel edge (m, > 0): one point (the centroid) per occupied voxel.
  void setVoxelSize(double m) { voxelSize_ = m; }
  /// Source-target pairs farther apart than this are ignored by ICP and GICP (m, > 0).
  void setMaxCorrespondenceDistance(double m) { maxDistance_ = m; }
  /// Outer iterations of the PCL method (>= 1). Using them all counts as not converged.
  void setMaxIterations(int n) { maxIterations_ = n; }
  /// Convergence: the last iteration moved the scan by less than `translationM` (m, > 0) and turned
  /// it by less than `rotationDeg` (degrees, > 0).
  void setConvergenceThresholds(double translationM, double rotationDeg) {
    epsTranslation_ = translationM;
    epsRotationDeg_ = rotationDeg;
  }
  /// The distance within which a point counts as an inlier for fitness, RMS, inlier fraction and
  /// observability (m, > 0). Default (NaN): 3 * voxel size.
  void setInlierDistance(double m) { inlierDistance_ = m; haveInlierDistance_ = true; }
  /// The largest accepted fitness (m^2, > 0). Default (NaN): 2 * voxel size squared.
  void setMaxFitness(double m2) { maxFitness_ = m2; haveMaxFitness_ = true; }
  /// The smallest accepted inlier fraction, in [0, 1].
  void setMinInlierFraction(double f) { minInliers_ = f; }
  /// The smallest accepted observability (>= 0; 0 disables the check).
  void setMinObservability(double v) { minObservability_ = v; }
  /// NDT cell edge (m, > 0).
  void setNdtResolution(double m) { ndtResolution_ = m; }

  [[nodiscard]] RegistrationMethod method() const { return method_; }
  [[nodiscard]] double voxelSize() const { return voxelSize_; }
  [[nodiscard]] double maxCorrespondenceDistance() const { return maxDistance_; }
  [[nodiscard]] int maxIterations() const { return maxIterations_; }
  [[nodiscard]] double inlierDistance() const;
  [[nodiscard]] double maxFitness() const;
  [[nodiscard]] double minInlierFraction() const { return minInliers_; }
  [[nodiscard]] double minObservability() const { return minObservability_; }

  /// Checks the input (std::logic_error without scans) and every parameter (std::invalid_argument
  /// "ScanRegistration: parameter '<name>' ..." with the value and the allowed range; 'reference'
  /// against the number of scans). compute() calls it.
  void validate() const;
  /// Validates, then registers every scan. Scans that cannot be registered (too few points, no
  /// overlap, PCL failures) are reported as not converged, never thrown.
  /// \param[out] result one ScanAlignment per input scan, in input order (overwritten).
  void compute(RegistrationResult& result) const;
  [[nodiscard]] const char* className() const override { return "ScanRegistration"; }

 private:
  InputPtr<std::vector<ScanCloud>> scans_;
  RegistrationMethod method_ = RegistrationMethod::Gicp;
  std::size_t reference_ = 0;
  double voxelSize_ = 0.05;
  double maxDistance_ = 0.5;
  int maxIterations_ = 100;
  double epsTranslation_ = 1e-4;
  double epsRotationDeg_ = 1e-3;
  double inlierDistance_ = std::numeric_limits<double>::quiet_NaN();
  double maxFitness_ = std::numeric_limits<double>::quiet_NaN();
  bool haveInlierDistance_ = false;  ///< set (else 3 * voxel size), so that a NaN set is refused
  bool haveMaxFitness_ = false;
  double minInliers_ = 0.3;
  double minObservability_ = 0.02;
  double ndtResolution_ = 0.5;
};

/// Moves a scan by a world-frame rigid correction: points p -> correction * p, miss directions
/// d -> R d, pose -> correction * pose. With correction = corrected * initial^-1 this puts the scan
/// where its corrected pose says.
/// \param[in,out] scan       the scan.
/// \param[in]     correction the world-frame motion (ScanAlignment::correction).
void applyCorrection(ScanCloud& scan, const Eigen::Isometry3d& correction);

/// The pose as a rigid transform (scanner to world) and back.
[[nodiscard]] Eigen::Isometry3d toIsometry(const Pose& pose);
[[nodiscard]] Pose toPose(const Eigen::Isometry3d& t);

/// One point per occupied voxel of edge `voxelSize` (the grid aligned to multiples of voxelSize
/// from the world origin): the centroid of the voxel's points, in the order of the voxels' first
/// points. Non-finite points are skipped. Throws std::invalid_argument for voxelSize <= 0.
/// \param[in] points    world points (m).
/// \param[in] voxelSize the voxel edge (m).
[[nodiscard]] PointSet voxelDownsample(const PointSet& points, double voxelSize);

}  // namespace voxnav
