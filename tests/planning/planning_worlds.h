#pragma once
// Worlds and a small pipeline for the planning tests: box scripts at 10 cm (fast, also under ASan),
// the navigable space of the pedestrian, the targets, and visibility from a given set of stations.

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <voxnav/builders/box_script.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/planning/candidates.h>
#include <voxnav/planning/station_planner.h>
#include <voxnav/planning/visibility.h>
#include <voxnav/simulation/voxel_scene.h>

namespace voxnav::test {

inline std::shared_ptr<const VoxelModel> modelFrom(const std::string& script) {
  return std::make_shared<const VoxelModel>(rasterizeBoxes(evaluateBoxScript(script, "<test>")));
}

/// A coarse scanner: 1 degree steps, full dome (elevation 90 .. -90), 0.3 .. maxRange m, no noise.
inline ScannerModel coarseScanner(double maxRange = 30.0, double elevationMin = -90.0) {
  ScannerModel s = ScannerModel::demo();
  s.name = "test";
  s.azimuthStepDeg = 1.0;
  s.columns = 360;
  s.elevationStepDeg = 1.0;
  s.elevationMaxDeg = 90.0;
  s.rows = static_cast<int>(std::lround(90.0 - elevationMin)) + 1;
  s.minRange = 0.3;
  s.maxRange = maxRange;
  return s;
}

/// Everything a plan needs, for one model.
struct PlanWorld {
  std::shared_ptr<const VoxelModel> model;
  NavigableSpaceResult space;
  PlanTargets targets;
  std::shared_ptr<VoxelScene> scene;

  /// \param minArea 0: the largest component of navigable space (in these open-topped worlds the
  ///                wall tops are navigable too, in a ring smaller than any room); else every
  ///                component of at least minArea m^2.
  explicit PlanWorld(const std::string& script, const TargetOptions& to = {}, double minArea = 0.0)
      : model(modelFrom(script)) {
    NavigableSpace nav;
    nav.setInputGrid(*model);
    if (minArea > 0.0) nav.keepAllAbove(minArea);
    nav.compute(space);
    buildTargets(*model, space, to, targets);
    scene = std::make_shared<VoxelScene>(model, ClassScheme::Model);
  }

  [[nodiscard]] CandidateSet candidates(double spacing, double clearance = 0.3, double height = 1.5) const {
    CandidateGenerator gen;
    gen.setInputModel(*model);
    gen.setInputSpace(space);
    gen.setSpacing(spacing);
    gen.setClearance(clearance);
    gen.setScannerHeight(height);
    CandidateSet out;
    gen.compute(out);
    return out;
  }

  [[nodiscard]] Visibility visibility(const std::vector<Station>& stations, const ScannerModel& scanner,
                                      double incidenceLimit = 80.0,
                                      double floorSpacing = std::numeric_limits<double>::infinity(), int threads = 0) const {
    VisibilityAnalysis va;
    va.setScene(*scene);
    va.setInputTargets(targets);
    va.setInputCandidates(stations);
    va.setScanner(scanner);
    va.setIncidenceLimit(incidenceLimit);
    va.setMaxFloorSpacing(floorSpacing);
    va.setThreads(threads);
    Visibility v;
    va.compute(v);
    return v;
  }
};

/// An L-shaped room at 10 cm: two arms of 8 x 2 m (x from 0.5 to 8.5 along y 0.5..2.5, and y from
/// 0.5 to 8.5 along x 0.5..2.5), walls 0.2 m thick (too narrow to stand on) and 2.7 m high on a
/// 0.1 m slab, open at the top.
inline const char* kLRoom =
    "grid(size = (9, 9, 3), voxel = 10cm)\n"
    "add box((0.3, 0.3, 0), (8.7, 2.7, 2.8))\n"
    "add box((0.3, 0.3, 0), (2.7, 8.7, 2.8))\n"
    "sub box((0.5, 0.5, 0.1), (8.5, 2.5, 2.8))\n"
    "sub box((0.5, 0.5, 0.1), (2.5, 8.5, 2.8))\n";

}  // namespace voxnav::test
