/// \file scan_registration_parameters.cpp
/// \brief ScanRegistration's inputs, parameter defaults and validation: kept apart from the
///        PCL translation unit (scan_registration.cpp), which takes minutes to compile.

#include <cmath>
#include <string>

#include <voxnav/registration/scan_registration.h>

namespace voxnav {

const std::vector<ScanCloud>& ScanRegistration::scans() const {
  static const std::vector<ScanCloud> none;
  return scans_ ? *scans_ : none;
}

double ScanRegistration::inlierDistance() const {
  return std::isnan(inlierDistance_) ? 3.0 * voxelSize_ : inlierDistance_;
}

double ScanRegistration::maxFitness() const { return std::isnan(maxFitness_) ? 2.0 * voxelSize_ * voxelSize_ : maxFitness_; }

void ScanRegistration::validate() const {
  if (!scans_ || scans_->empty()) fail("no input scans; call setInputScans() first");
  if (reference_ >= scans_->size()) {
    badParameter("reference", "(index " + std::to_string(reference_) + ") is out of range for " +
                                  std::to_string(scans_->size()) + " scans");
  }
  if (method_ != RegistrationMethod::Icp && method_ != RegistrationMethod::Gicp && method_ != RegistrationMethod::Ndt) {
    badParameter("method", "is not Icp, Gicp or Ndt");
  }
  auto positive = [this](const char* name, double v, const char* unit) {
    if (!(std::isfinite(v) && v > 0.0)) badParameter(name, std::string("must be a positive number of ") + unit + ", got " + number(v));
  };
  positive("voxelSize", voxelSize_, "metres");
  positive("maxCorrespondenceDistance", maxDistance_, "metres");
  if (maxIterations_ < 1) badParameter("maxIterations", "must be at least 1, got " + std::to_string(maxIterations_));
  if (!(std::isfinite(epsTranslation_) && epsTranslation_ > 0.0 && std::isfinite(epsRotationDeg_) && epsRotationDeg_ > 0.0)) {
    badParameter("convergenceThresholds", "must be positive (m, degrees), got " + number(epsTranslation_) + ", " +
                                              number(epsRotationDeg_));
  }
  if (haveInlierDistance_) positive("inlierDistance", inlierDistance_, "metres");
  if (haveMaxFitness_) positive("maxFitness", maxFitness_, "square metres");
  if (!(minInliers_ >= 0.0 && minInliers_ <= 1.0)) {
    badParameter("minInlierFraction", "must lie in [0, 1], got " + number(minInliers_));
  }
  if (!(std::isfinite(minObservability_) && minObservability_ >= 0.0)) {
    badParameter("minObservability", "must be >= 0, got " + number(minObservability_));
  }
  positive("ndtResolution", ndtResolution_, "metres");
}

}  // namespace voxnav
