#pragma once
/// \file carving_job.h
/// \brief What `voxnav carve` and `voxnav demo` share about carved models: the pictures of the
///        paper's Fig. 5 and the JSON of the carving and of its evaluation against a truth model
///        (pipeline/carving_study.h).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <voxnav/carving/carving_evaluation.h>
#include <voxnav/carving/three_class_carver.h>
#include <voxnav/carving/evidence_completion.h>
#include <voxnav/pipeline/carving_study.h>

namespace voxnav::cli {

/// Writes `<prefix>hard.png`, `<prefix>transparent.png` and `<prefix>hard_unknown.png` (oblique views
/// of the hard voxels, the transparent ones, and hard + unknown, cut at `cutZ` m when finite) into
/// outDir and returns their names.
std::vector<std::string> writeCarvedPictures(const VoxelModel& carved, const std::string& outDir,
                                             const std::string& prefix, double cutZ);

/// The class counts and carving statistics (its time, carved.stats.seconds, is the caller's
/// "seconds" step "carve").
[[nodiscard]] nlohmann::json carvingJson(const CarvedModel& carved);

/// What evidence completion did (per station and in all; its time is the caller's step "evidence").
[[nodiscard]] nlohmann::json evidenceJson(const EvidenceStats& stats);

/// The comparison of pipeline::compareWithTruth() as JSON.
[[nodiscard]] nlohmann::json truthJson(const pipeline::TruthComparison& c);

}  // namespace voxnav::cli
