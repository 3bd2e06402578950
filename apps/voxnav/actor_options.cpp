/// \file actor_options.cpp
/// \brief The actor options shared by `voxnav navigate` and `voxnav plan` (actor_options.h).

#include "actor_options.h"

#include <cstdio>

#include <CLI/CLI.hpp>

namespace voxnav::cli {

std::string actorPresetsHelp() {
  std::string help;
  for (const std::string& name : Actor::presetNames()) {
    const Actor p = Actor::preset(name);
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s (height %.2f m, clearance %.2f m, step %.2f m, layer %.2f m)", name.c_str(), p.height,
                  p.clearance, p.maxStep, p.layerThickness);
    help += (help.empty() ? "" : ", ") + std::string(buf);
  }
  return help;
}

void addActorOptions(CLI::App& c, ActorArgs& a, const std::string& clearanceOption) {
  c.add_option("--actor", a.preset, "Actor preset: " + actorPresetsHelp() + "; the options below override its values")
      ->check(CLI::IsMember(Actor::presetNames()))
      ->capture_default_str();
  c.add_option("--height", a.height, "Actor: air needed above the floor (m; default: the preset's)");
  c.add_option(clearanceOption, a.clearance, "Actor: free radius around the vertical line above the floor (m; default: the preset's)");
  c.add_option("--max-step", a.maxStep, "Actor: highest climbable step (m; default: the preset's)");
  c.add_option("--layer", a.layer, "Actor: navigable layer thickness above the floor, more than the step (m; default: the preset's)");
}

Actor actorFrom(const ActorArgs& a, bool validate) {
  Actor actor = Actor::preset(a.preset);
  if (std::isfinite(a.height)) actor.height = a.height;
  if (std::isfinite(a.clearance)) actor.clearance = a.clearance;
  if (std::isfinite(a.maxStep)) actor.maxStep = a.maxStep;
  if (std::isfinite(a.layer)) actor.layerThickness = a.layer;
  if (validate) actor.validate();
  return actor;
}

}  // namespace voxnav::cli
