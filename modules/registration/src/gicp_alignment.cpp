// GICP (plane-to-plane, BFGS steps) through PCL: one of the three methods of
// ScanRegistration. scan_registration.cpp holds the essay on the methods, the judgement of a result
// and the loop over the scans; each method has its own TU so that PCL's registration templates
// compile in parallel.
// Built with Debian's precompiled PCL instances (k-d tree, search); see CMakeLists.txt.

#include "pcl_alignment.h"

#include <cmath>
#include <string>

#include <pcl/registration/gicp.h>

namespace voxnav::detail {

PclOutcome alignGicp(const PclParams& p, const PclCloud::Ptr& source, const PclCloud::Ptr& target) {
  PclOutcome out;
  PclCloud aligned;
  const std::string budget = iterationBudgetMessage(p);
  Exposed<pcl::GeneralizedIterativeClosestPoint<PclPoint, PclPoint>> gicp;
  gicp.setInputSource(source);
  gicp.setInputTarget(target);
  gicp.setMaxCorrespondenceDistance(p.maxDistance);
  gicp.setMaximumIterations(p.maxIterations);
  // GICP stops when no matrix entry changed by more than these (translation in m, rotation
  // entries ~ radians).
  gicp.setTransformationEpsilon(p.epsT);
  gicp.setRotationEpsilon(p.epsR);
  gicp.align(aligned);
  out.transform = gicp.getFinalTransformation();
  out.iterations = gicp.iterations();
  out.pclConverged = gicp.hasConverged();
  // PCL's GICP sets converged also when it reaches max_iterations_; only an earlier stop is
  // the step criterion. It stops unconverged when an optimisation step fails (too few
  // correspondences for BFGS).
  out.byCriterion = out.pclConverged && out.iterations < p.maxIterations;
  if (!out.pclConverged) {
    out.failure = "the optimisation failed (too few correspondences within the max correspondence distance)";
  } else if (!out.byCriterion) {
    out.failure = budget;
  }
  return out;
}

}  // namespace voxnav::detail
