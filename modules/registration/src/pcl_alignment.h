// Private to the registration module (not installed): what scan_registration.cpp and the three
// method TUs (icp_alignment.cpp, gicp_alignment.cpp, ndt_alignment.cpp) share. The methods live in
// separate TUs so that PCL's registration templates compile in parallel, and so that only NDT needs
// PCL_NO_PRECOMPILE (see CMakeLists.txt).
#pragma once

#include <string>

#include <Eigen/Core>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <voxnav/registration/scan_registration.h>

namespace voxnav::detail {

using PclPoint = pcl::PointXYZ;
using PclCloud = pcl::PointCloud<PclPoint>;

/// PCL keeps the iteration count protected; these expose it.
template <class Base>
class Exposed : public Base {
 public:
  [[nodiscard]] int iterations() const { return this->nr_iterations_; }
};

/// What one PCL alignment returned, in the shifted frame of ScanRegistration::compute.
struct PclOutcome {
  Eigen::Matrix4f transform = Eigen::Matrix4f::Identity();  ///< in the shifted frame
  int iterations = 0;
  bool pclConverged = false;
  bool byCriterion = false;
  std::string failure;  ///< why PCL stopped without its criterion
};

/// The parameters the PCL methods take (already validated by ScanRegistration).
struct PclParams {
  RegistrationMethod method;
  double maxDistance;
  int maxIterations;
  double epsT, epsR;  // m, radians
  double ndtResolution;
};

inline std::string iterationBudgetMessage(const PclParams& p) {
  return "used all " + std::to_string(p.maxIterations) + " iterations without meeting the step criterion";
}

/// Each aligns `source` onto `target` (both in the shifted frame) from the identity.
PclOutcome alignIcp(const PclParams& p, const PclCloud::Ptr& source, const PclCloud::Ptr& target);
PclOutcome alignGicp(const PclParams& p, const PclCloud::Ptr& source, const PclCloud::Ptr& target);
PclOutcome alignNdt(const PclParams& p, const PclCloud::Ptr& source, const PclCloud::Ptr& target);

}  // namespace voxnav::detail
