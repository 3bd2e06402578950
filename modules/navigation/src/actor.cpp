#include <voxnav/navigation/actor.h>

#include <cmath>
#include <stdexcept>

#include <voxnav/core/grid_geometry.h>

namespace voxnav {

Actor Actor::preset(const std::string& name) {
  if (name == "pedestrian") return pedestrian();
  if (name == "wheelchair") return wheelchair();
  if (name == "child") return child();
  throw std::invalid_argument("unknown actor '" + name + "' (expected pedestrian, wheelchair or child)");
}

void Actor::validate() const {
  auto positive = [](double v, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string("Actor: ") + what + " must be > 0");
  };
  positive(height, "height");
  positive(layerThickness, "layer thickness");
  if (!(clearance >= 0.0) || !std::isfinite(clearance)) throw std::invalid_argument("Actor: clearance must be >= 0");
  if (!(maxStep >= 0.0) || !std::isfinite(maxStep)) throw std::invalid_argument("Actor: maximum step must be >= 0");
  if (maxStep >= height) throw std::invalid_argument("Actor: maximum step must be below the height");
  // The layer must reach above the step, or the layers on two floors one step apart cannot touch.
  if (layerThickness <= maxStep) throw std::invalid_argument("Actor: layer thickness must be above the maximum step");
}

int ActorKernel::diskArea() const {
  int n = 0;
  for (int w : halfWidth) n += 2 * w + 1;
  return n;
}

ActorKernel ActorKernel::of(const Actor& actor, double voxelSize) {
  actor.validate();
  const GridGeometry g({1, 1, 1}, {0, 0, 0}, voxelSize);
  g.validate("ActorKernel");
  ActorKernel k;
  k.stick = g.metresToVoxels(actor.maxStep);
  const int air = g.metresToVoxels(actor.height);
  k.cylinderHeight = air - k.stick;
  k.layer = std::max(1, g.metresToVoxels(actor.layerThickness));
  if (k.cylinderHeight < 1) {
    throw std::invalid_argument("ActorKernel: the actor's height (" + std::to_string(actor.height) +
                                " m) is not above its step at " + std::to_string(voxelSize) + " m voxels");
  }
  const int r = g.metresToVoxels(actor.clearance);  // disk radius r + 0.5 voxels
  k.radius2x4 = (2 * r + 1) * (2 * r + 1);
  for (int dy = -r; dy <= r; ++dy) {
    int w = 0;
    while (4 * ((w + 1) * (w + 1) + dy * dy) <= k.radius2x4) ++w;
    k.halfWidth.push_back(w);
  }
  return k;
}

}  // namespace voxnav
