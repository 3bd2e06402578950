// NDT (Newton steps on a grid of Gaussians, More-Thuente line search) through PCL: one of the three methods of
// ScanRegistration. scan_registration.cpp holds the essay on the methods, the judgement of a result
// and the loop over the scans; each method has its own TU so that PCL's registration templates
// compile in parallel.
// The only registration TU built with PCL_NO_PRECOMPILE: NDT's VoxelGridCovariance must be compiled
// here, not taken from libpcl_filters (ABI mismatch, heap-buffer-overflow under ASan; see CMakeLists.txt).

#include "pcl_alignment.h"

#include <cmath>
#include <string>

#include <pcl/registration/ndt.h>

namespace voxnav::detail {

PclOutcome alignNdt(const PclParams& p, const PclCloud::Ptr& source, const PclCloud::Ptr& target) {
  PclOutcome out;
  PclCloud aligned;
  const std::string budget = iterationBudgetMessage(p);
  Exposed<pcl::NormalDistributionsTransform<PclPoint, PclPoint>> ndt;
  ndt.setResolution(static_cast<float>(p.ndtResolution));
  ndt.setInputSource(source);
  ndt.setInputTarget(target);
  ndt.setMaximumIterations(p.maxIterations);
  // PCL's NDT compares the squared translation of a step with this, and the cosine of its
  // angle with the rotation epsilon.
  ndt.setTransformationEpsilon(p.epsT * p.epsT);
  ndt.setTransformationRotationEpsilon(std::cos(p.epsR));
  ndt.align(aligned);
  out.transform = ndt.getFinalTransformation();
  out.iterations = ndt.iterations();
  out.pclConverged = ndt.hasConverged();
  out.byCriterion = out.pclConverged && out.iterations < p.maxIterations;
  if (!out.pclConverged) {
    out.failure = "NDT found no usable gradient (no target cells near the scan)";
  } else if (!out.byCriterion) {
    out.failure = budget;
  }
  return out;
}

}  // namespace voxnav::detail
