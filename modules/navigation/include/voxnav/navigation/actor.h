#pragma once
/// \file actor.h
/// \brief The actor whose navigable space is computed, in metres, and its kernel in voxels.
///
/// The paper's pedestrian (after Koopman 2016): 1.80 m tall, 0.20 m clearance around the vertical
/// line, steps up to 0.25 m, a 0.30 m layer. At 5 cm voxels its kernel is exactly the paper's: the
/// floor voxel itself (the kernel's origin, at the bottom of the stick), a stick of 5 voxels above
/// it, and on the stick a cylinder 31 voxels high and 9 voxels in diameter, so that a floor voxel
/// has 36 voxels (1.80 m) of air above it; and a 6-voxel layer.
///
/// Conversion (GridGeometry::metresToVoxels rounds to nearest):
///   stick     = round(maxStep / s)                         (0.25 m -> 5)
///   air       = round(height / s)                          (1.80 m -> 36 voxels above the floor voxel)
///   cylinder  = air - stick                                (31)
///   radius    = round(clearance / s) + 0.5  voxels, a disk of voxels whose centres lie within it
///               of the axis: diameter 2*round(clearance/s)+1  (0.20 m -> 4.5 -> 9 voxels, 69 in the disk)
///   layer     = round(layerThickness / s)                  (0.30 m -> 6)

#include <string>
#include <vector>

namespace voxnav {

struct Actor {
  double height = 1.80;          ///< air needed above the floor (m)
  double clearance = 0.20;       ///< free radius around the vertical line above the floor voxel (m)
  double maxStep = 0.25;         ///< highest step the actor climbs (m)
  double layerThickness = 0.30;  ///< height of the navigable layer above the floor (m); > maxStep
  std::string name = "pedestrian";

  /// The paper's actor: 1.80 m, 0.20 m, 0.25 m, 0.30 m.
  [[nodiscard]] static Actor pedestrian() { return {}; }
  /// A wheelchair user: 1.50 m high seated, 0.40 m clearance (0.80 m wide passages), thresholds of
  /// at most 0.05 m: no stairs.
  [[nodiscard]] static Actor wheelchair() { return {1.50, 0.40, 0.05, 0.10, "wheelchair"}; }
  /// A child: 1.20 m, 0.15 m clearance, steps up to 0.20 m.
  [[nodiscard]] static Actor child() { return {1.20, 0.15, 0.20, 0.25, "child"}; }
  /// "pedestrian", "wheelchair" or "child"; std::invalid_argument otherwise.
  [[nodiscard]] static Actor preset(const std::string& name);
  [[nodiscard]] static std::vector<std::string> presetNames() { return {"pedestrian", "wheelchair", "child"}; }

  /// Throws std::invalid_argument naming the bad field (non-positive, or layer <= step).
  void validate() const;
};

/// An actor's kernel in voxels (see the file comment for the conversion).
struct ActorKernel {
  int stick = 0;           ///< voxels above the floor voxel tested on the axis only
  int cylinderHeight = 0;  ///< voxels above the stick tested over the whole disk
  int radius2x4 = 0;       ///< 4 * (disk radius in voxels)^2, an integer: (2r)^2 with 2r odd
  int layer = 0;           ///< voxels of the navigable layer above the floor voxel
  std::vector<int> halfWidth;  ///< disk row half-widths: row dy = -R..R (index dy + R) spans dx = -w..w

  [[nodiscard]] int air() const { return stick + cylinderHeight; }  ///< voxels of air above the floor voxel
  [[nodiscard]] int reach() const { return static_cast<int>(halfWidth.size() / 2); }  ///< R
  [[nodiscard]] bool inDisk(int dx, int dy) const { return 4 * (dx * dx + dy * dy) <= radius2x4; }
  /// Number of voxels of the disk.
  [[nodiscard]] int diskArea() const;
  /// Number of kernel voxels besides the floor voxel: stick + cylinderHeight * diskArea (2144 for the pedestrian at 5 cm).
  [[nodiscard]] int taps() const { return stick + cylinderHeight * diskArea(); }

  /// The kernel of `actor` at voxel size `voxelSize` (m). Throws std::invalid_argument when the
  /// actor is invalid or the kernel is degenerate (height not above the step).
  [[nodiscard]] static ActorKernel of(const Actor& actor, double voxelSize);
};

}  // namespace voxnav
