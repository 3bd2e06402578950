#pragma once
/// \file actor_options.h
/// \brief The actor options shared by `voxnav navigate` and `voxnav plan`: a preset whose four
///        values the help names, and overrides in metres.

#include <cmath>
#include <string>

#include <voxnav/navigation/actor.h>

namespace CLI {
class App;
}  // namespace CLI

namespace voxnav::cli {

/// The options as given; NaN: the preset's value.
struct ActorArgs {
  std::string preset = "pedestrian";
  double height = NAN, clearance = NAN, maxStep = NAN, layer = NAN;
};

/// "pedestrian (height 1.80 m, clearance 0.20 m, step 0.25 m, layer 0.30 m), wheelchair (...), child (...)":
/// every preset with its values, from Actor itself.
[[nodiscard]] std::string actorPresetsHelp();

/// Adds --actor, --height, `clearanceOption` (navigate: --clearance; plan: --actor-clearance, as
/// its --clearance is the scanner's), --max-step and --layer.
void addActorOptions(CLI::App& c, ActorArgs& a, const std::string& clearanceOption);

/// The preset with the overrides given. Without `validate`, the caller finishes the actor first
/// (the air-layer mode sets the step) and validates it then.
[[nodiscard]] Actor actorFrom(const ActorArgs& a, bool validate = true);

}  // namespace voxnav::cli
