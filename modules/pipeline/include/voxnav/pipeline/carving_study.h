#pragma once
/// \file carving_study.h
/// \brief "Carve scans and evaluate": a carved model against the hand-made model it was scanned
///        from (classes and navigable floors), and one row of the number-of-stations study (what
///        the first k stations recovered: floor, reachability of the exit, routable sources); the
///        carved model's pictures.

#include <memory>
#include <optional>
#include <vector>

#include <voxnav/carving/carving_evaluation.h>
#include <voxnav/carving/three_class_carver.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/pipeline/navigate.h>

namespace voxnav::pipeline {

/// A carved model against the truth it was scanned from: the class cross-tabulation, and the
/// navigable floors of both (the same actor and settings) compared.
struct TruthComparison {
  CarvingEvaluation classes;
  std::shared_ptr<NavigableSpaceResult> carvedSpace, truthSpace;
  FloorAgreement floors;
};

/// Evaluates `carved` (ClassScheme::Carved) against `truth` (ClassScheme::Model, the same grid) and
/// navigates both with the pedestrian actor, keeping in both the component at `keepAt` (m) when
/// given, else the largest. Throws std::invalid_argument when keepAt lies in no component.
[[nodiscard]] TruthComparison compareWithTruth(const VoxelModel& carved, const VoxelModel& truth,
                                               const std::optional<Eigen::Vector3d>& keepAt = std::nullopt);

/// What a set of stations recovered (one row of the number-of-stations study). Areas in m^2.
struct StationsStudyRow {
  std::size_t stations = 0;
  ClassCounts classes;
  double surfaceObserved = 0.0;  ///< fraction of the truth's surface voxels observed hard
  double floorArea = 0.0;        ///< the component at nav.seedPoint (0 when there is none)
  double allFloorArea = 0.0;     ///< every component of at least 1 m^2
  FloorAgreement floors;         ///< the component at the seed against truthSpace
  bool exitReached = false;      ///< the exits snap to that component
  std::size_t routable = 0;      ///< sources with a route to an exit
};

/// Navigates `carved` (the first `stations` stations carved) with nav.actor: all components of at
/// least 1 m^2, then the one containing nav.seedPoint, a distance field from nav.exits over it, and
/// routes from `sources`. Where the seed's surroundings or the exits were not observed as
/// navigable, the row says so (floorArea 0 or exitReached false) instead of throwing.
[[nodiscard]] StationsStudyRow stationsStudyRow(const VoxelModel& carved, std::size_t stations, const VoxelModel& truth,
                                                const NavigableSpaceResult& truthSpace, const NavigationSettings& nav,
                                                const std::vector<Eigen::Vector3d>& sources);

/// The carved model in pictures (the paper's Fig. 5): oblique views of its hard voxels
/// ("hard.png"), its transparent voxels ("transparent.png") and hard + unknown ("hard_unknown.png",
/// what blocks an actor), each class in its own colour, cut at `cutZ` m; NaN: at
/// defaultCutHeight(carved), so that the unknown around a building does not hide it as a box.
[[nodiscard]] std::vector<NamedImage> carvedPictures(const VoxelModel& carved, double cutZ);

/// Where a cut shows the rooms of a carved model: kCutAboveFloor above its most observed floor
/// (the height with the most hard voxels under a transparent one); NaN when no floor is seen.
[[nodiscard]] double defaultCutHeight(const VoxelModel& carved);
/// 1.2 m: a plan cut's height above the floor (below door heads, above furniture and sills).
inline constexpr double kCutAboveFloor = 1.2;

}  // namespace voxnav::pipeline
