#pragma once
/// \file carving_job.h
/// \brief What `voxnav carve` and `voxnav demo` share about carved models: the pictures of the
///        paper's Fig. 5, the evaluation against a truth model with its navigable floors, and the
///        JSON of both.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <voxnav/carving/carving_evaluation.h>
#include <voxnav/carving/three_class_carver.h>
#include <voxnav/navigation/navigable_space.h>

namespace voxnav::cli {

/// Writes `<prefix>hard.png`, `<prefix>transparent.png` and `<prefix>hard_unknown.png` (oblique views
/// of the hard voxels, the transparent ones, and hard + unknown, cut at `cutZ` m when finite) into
/// outDir and returns their names.
std::vector<std::string> writeCarvedPictures(const VoxelModel& carved, const std::string& outDir,
                                             const std::string& prefix, double cutZ);

/// The class counts and carving statistics.
[[nodiscard]] nlohmann::json carvingJson(const CarvedModel& carved);

/// A carved model against the truth it was scanned from: the class cross-tabulation, and the
/// navigable floors of both (the same actor and settings) compared.
struct TruthComparison {
  CarvingEvaluation classes;
  std::shared_ptr<NavigableSpaceResult> carvedSpace, truthSpace;
  FloorAgreement floors;
};

/// Evaluates `carved` against `truth` (same grid) and navigates both with the pedestrian actor,
/// keeping in both the component at `keepAt` (m) when given, else the largest.
[[nodiscard]] TruthComparison compareWithTruth(const VoxelModel& carved, const VoxelModel& truth,
                                               const std::optional<Eigen::Vector3d>& keepAt = std::nullopt);

[[nodiscard]] nlohmann::json truthJson(const TruthComparison& c);

}  // namespace voxnav::cli
