// ICP (point-to-point, closed-form SVD steps) through PCL: one of the three methods of
// ScanRegistration. scan_registration.cpp holds the essay on the methods, the judgement of a result
// and the loop over the scans; each method has its own TU so that PCL's registration templates
// compile in parallel.
// Built with Debian's precompiled PCL instances (k-d tree, search); see CMakeLists.txt.

#include "pcl_alignment.h"

#include <cmath>
#include <string>

#include <pcl/registration/icp.h>

namespace voxnav::detail {

PclOutcome alignIcp(const PclParams& p, const PclCloud::Ptr& source, const PclCloud::Ptr& target) {
  PclOutcome out;
  PclCloud aligned;
  const std::string budget = iterationBudgetMessage(p);
  Exposed<pcl::IterativeClosestPoint<PclPoint, PclPoint>> icp;
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaxCorrespondenceDistance(p.maxDistance);
  icp.setMaximumIterations(p.maxIterations);
  // PCL's ICP compares the squared translation of a step with this, and the cosine of its angle
  // with the rotation epsilon.
  icp.setTransformationEpsilon(p.epsT * p.epsT);
  icp.setTransformationRotationEpsilon(std::cos(p.epsR));
  icp.align(aligned);
  out.transform = icp.getFinalTransformation();
  out.iterations = icp.iterations();
  out.pclConverged = icp.hasConverged();
  using CC = pcl::registration::DefaultConvergenceCriteria<float>;
  const auto state = icp.getConvergeCriteria()->getConvergenceState();
  out.byCriterion = out.pclConverged && (state == CC::CONVERGENCE_CRITERIA_TRANSFORM ||
                                         state == CC::CONVERGENCE_CRITERIA_ABS_MSE ||
                                         state == CC::CONVERGENCE_CRITERIA_REL_MSE);
  if (state == CC::CONVERGENCE_CRITERIA_NO_CORRESPONDENCES) {
    out.failure = "too few correspondences within the max correspondence distance";
  } else if (!out.byCriterion) {
    out.failure = budget;
  }
  return out;
}

}  // namespace voxnav::detail
