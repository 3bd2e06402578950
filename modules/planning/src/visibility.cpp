// What each candidate sees (visibility.h).
//
// Why rays to targets and not simulated scans: a coarse simulated scan (say 1 degree) answers
// "which voxels does a beam end in", which undersamples exactly what matters (far floor, small
// rooms seen through a door) and would have to be converted back into targets; a full-resolution
// scan per candidate costs 0.2-0.5 M rays at 0.2 degrees, 500 candidates 100-250 M rays. Casting one
// ray per target that passes the scanner's limits costs a few thousand rays per candidate, is exact
// for line of sight (VoxelScene's walk is the one the simulation uses), and the scanner model's
// sampling enters through an explicit test (the beam spacing on the floor), so the answer does not
// depend on where the beams of a coarse scan happen to fall.
//
// Per candidate: every target is tested against the limits (range, elevation band, azimuths,
// incidence, floor sampling: a few dozen flops), the survivors are cast as one RayBatch from the
// scanner (threads = 1, as the candidates are spread over the threads), and a target is seen when the
// first hit is no nearer than r - 0.1 voxel. Cost O(candidates * targets) + O(rays * cells crossed).

#include <voxnav/planning/visibility.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <voxnav/core/parallel.h>

namespace voxnav {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const float kFaceNormal[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};

double resolvedSpacing(const PlanTargets& targets, double maxFloorSpacing) {
  return maxFloorSpacing > 0.0 ? maxFloorSpacing : targets.geometry.voxelSize;
}

}  // namespace

bool withinScannerLimits(const PlanTargets& targets, std::size_t t, const Pose& pose, const ScannerModel& scanner,
                         double incidenceLimitDeg, double maxFloorSpacing, Eigen::Vector3f& rayTarget) {
  const Eigen::Vector3f origin = pose.position.cast<float>();
  const float half = static_cast<float>(0.5 * targets.geometry.voxelSize);
  Eigen::Vector3f p = targets.point[t];
  Eigen::Vector3f n(0, 0, 1);
  double cosInc = 0.0;
  if (targets.isFloor(t)) {
    const Eigen::Vector3f v = origin - p;
    const float len = v.norm();
    if (!(len > 0.0f)) return false;
    cosInc = v.z() / len;
  } else {
    // The air face turned most towards the scanner.
    const std::uint8_t faces = targets.faces[t];
    bool any = false;
    for (int f = 0; f < 6; ++f) {
      if (!(faces & (1u << f))) continue;
      const Eigen::Vector3f nf(kFaceNormal[f][0], kFaceNormal[f][1], kFaceNormal[f][2]);
      const Eigen::Vector3f c = targets.point[t] + half * nf;
      const Eigen::Vector3f v = origin - c;
      const float len = v.norm();
      if (!(len > 0.0f)) continue;
      const double ci = nf.dot(v) / len;
      if (ci > cosInc) {
        cosInc = ci;
        p = c;
        n = nf;
        any = true;
      }
    }
    if (!any) return false;
  }
  if (!(cosInc > std::cos(incidenceLimitDeg * kDeg))) return false;
  const Eigen::Vector3d d = (p - origin).cast<double>();
  const double r = d.norm();
  if (r < scanner.minRange || r > scanner.maxRange) return false;
  const Eigen::Vector3d ds = pose.orientation.conjugate() * (d / r);
  const double el = std::asin(std::max(-1.0, std::min(1.0, ds.z()))) / kDeg;
  const double elMin = scanner.elevationMaxDeg - (scanner.rows - 1) * scanner.elevationStepDeg;
  if (el > scanner.elevationMaxDeg + 0.5 * scanner.elevationStepDeg || el < elMin - 0.5 * scanner.elevationStepDeg) {
    return false;
  }
  const double span = scanner.columns * scanner.azimuthStepDeg;
  if (span < 360.0 - 1e-9 && std::hypot(ds.x(), ds.y()) > 1e-12) {
    const double theta = std::atan2(ds.y(), ds.x()) / kDeg;
    const double rel = std::fmod(theta - scanner.azimuthStartDeg + 720.0, 360.0);
    const double last = (scanner.columns - 1) * scanner.azimuthStepDeg;
    if (rel > last + 0.5 * scanner.azimuthStepDeg && rel < 360.0 - 0.5 * scanner.azimuthStepDeg) return false;
  }
  if (targets.isFloor(t)) {
    const double spacing = std::max(r * scanner.elevationStepDeg * kDeg / cosInc,
                                    r * std::cos(el * kDeg) * scanner.azimuthStepDeg * kDeg);
    if (spacing > resolvedSpacing(targets, maxFloorSpacing)) return false;
  }
  (void)n;
  rayTarget = p;
  return true;
}

void computeVisibility(const RayScene& scene, const PlanTargets& targets, const std::vector<Station>& candidates,
                       const ScannerModel& scanner, const VisibilityOptions& o, Visibility& out) {
  try {
    scanner.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("computeVisibility: ") + e.what());
  }
  if (!(o.incidenceLimitDeg > 0.0 && o.incidenceLimitDeg <= 90.0)) {
    throw std::invalid_argument("computeVisibility: incidence limit must lie in (0, 90] degrees");
  }
  if (!(o.maxFloorSpacing >= 0.0)) throw std::invalid_argument("computeVisibility: floor spacing must be >= 0 m");
  if (o.threads < 0) throw std::invalid_argument("computeVisibility: threads must be >= 0");
  const auto start = std::chrono::steady_clock::now();
  out = Visibility{};
  out.maxFloorSpacing = resolvedSpacing(targets, o.maxFloorSpacing);
  out.seen.assign(candidates.size(), {});
  std::vector<std::size_t> tests(candidates.size(), 0), rays(candidates.size(), 0);
  const float tol = static_cast<float>(0.1 * targets.geometry.voxelSize);
  detail::parallelFor(candidates.size(), o.threads, [&](std::size_t ci) {
    const Pose& pose = candidates[ci].pose;
    const Eigen::Vector3f origin = pose.position.cast<float>();
    std::vector<std::uint32_t> ids;
    std::vector<Eigen::Vector3f> dirs;
    std::vector<float> dist;
    Eigen::Vector3f q;
    for (std::size_t t = 0; t < targets.size(); ++t) {
      if (!withinScannerLimits(targets, t, pose, scanner, o.incidenceLimitDeg, o.maxFloorSpacing, q)) continue;
      const Eigen::Vector3f d = q - origin;
      const float r = d.norm();
      ids.push_back(static_cast<std::uint32_t>(t));
      dirs.push_back(d / r);
      dist.push_back(r);
    }
    tests[ci] = targets.size();
    rays[ci] = ids.size();
    if (ids.empty()) return;
    RayBatch batch;
    batch.origin = origin;
    batch.directions = dirs.data();
    batch.count = dirs.size();
    batch.tNear = 0.0f;
    batch.tFar = static_cast<float>(scanner.maxRange) + 1.0f;
    RayHits hits;
    scene.intersect(batch, hits, false, 1);
    std::vector<std::uint32_t>& seen = out.seen[ci];
    for (std::size_t k = 0; k < ids.size(); ++k) {
      if (hits.distance[k] >= dist[k] - tol) seen.push_back(ids[k]);
    }
  });
  for (std::size_t ci = 0; ci < candidates.size(); ++ci) {
    out.tests += tests[ci];
    out.rays += rays[ci];
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void VisibilityAnalysis::validate() const {
  if (!scene_) fail("no scene; call setScene() first");
  if (!targets_) fail("no input targets; call setInputTargets() first");
  if (!candidates_) fail("no input candidates; call setInputCandidates() first");
  try {
    scanner_.validate();
  } catch (const std::invalid_argument& e) {
    badParameter("scanner", e.what());
  }
  if (!(options_.incidenceLimitDeg > 0.0 && options_.incidenceLimitDeg <= 90.0)) {
    badParameter("incidenceLimit", "must lie in (0, 90] degrees, got " + number(options_.incidenceLimitDeg));
  }
  if (!(options_.maxFloorSpacing >= 0.0)) {
    badParameter("maxFloorSpacing", "must be >= 0 m (0: the voxel size), got " + number(options_.maxFloorSpacing));
  }
  if (options_.threads < 0) badParameter("threads", "must be >= 0 (0: all cores), got " + number(options_.threads));
}

void VisibilityAnalysis::compute(Visibility& out) const {
  validate();
  computeVisibility(*scene_, *targets_, *candidates_, scanner_, options_, out);
}

}  // namespace voxnav
