#pragma once
/// \file voxel_class.h
/// \brief The meaning of voxel values in models.
///
/// A *model* (built from boxes, floor plans or meshes) is a DenseGrid<uint8_t> of ModelClass.
/// A *carved* model (reconstructed from scans) is a DenseGrid<uint8_t> of CarvedClass: what the
/// beams observed (unknown, transparent, hard), and, after evidence completion
/// (carving/scan_evidence.h), what the scanner's presence and its sampling imply without a beam
/// having shown it (inferred transparent, inferred hard). Inferred classes act as their observed
/// counterparts for navigation; they are kept apart so that a route can say how much of it stands
/// on inferred floor.
/// The numeric values are part of the file format (NRRD key `voxnav_classes`) and never change.

#include <cstdint>
#include <string>

#include <voxnav/core/dense_grid.h>

namespace voxnav {

enum class ModelClass : std::uint8_t { Air = 0, Hard = 1 };
enum class CarvedClass : std::uint8_t {
  Unknown = 0,
  Transparent = 1,          ///< a beam crossed it
  Hard = 2,                 ///< a beam ended in it
  InferredTransparent = 3,  ///< no beam crossed it, but the evidence says it is empty (e.g. the scanner stood there)
  InferredHard = 4,         ///< no beam ended in it, but the evidence says it is floor (e.g. a sampling gap)
};

constexpr std::uint8_t kAir = static_cast<std::uint8_t>(ModelClass::Air);
constexpr std::uint8_t kHard = static_cast<std::uint8_t>(ModelClass::Hard);
constexpr std::uint8_t kUnknown = static_cast<std::uint8_t>(CarvedClass::Unknown);
constexpr std::uint8_t kTransparent = static_cast<std::uint8_t>(CarvedClass::Transparent);
constexpr std::uint8_t kCarvedHard = static_cast<std::uint8_t>(CarvedClass::Hard);
constexpr std::uint8_t kInferredTransparent = static_cast<std::uint8_t>(CarvedClass::InferredTransparent);
constexpr std::uint8_t kInferredHard = static_cast<std::uint8_t>(CarvedClass::InferredHard);

/// Which class scheme a grid's values follow.
enum class ClassScheme { Model, Carved };

/// A model: 0 air, 1 hard.
using VoxelModel = DenseGrid<std::uint8_t>;

/// "air/hard" or "unknown/transparent/hard/inferred-transparent/inferred-hard": the value of the
/// NRRD key voxnav_classes.
[[nodiscard]] const char* classSchemeName(ClassScheme scheme);
/// Inverse of classSchemeName (also accepts "unknown/transparent/hard", the name before the
/// inferred classes existed); throws std::invalid_argument for other strings.
[[nodiscard]] ClassScheme parseClassScheme(const std::string& name);

/// The largest value of a scheme (1 for models, 4 for carved models).
[[nodiscard]] inline std::uint8_t largestClass(ClassScheme scheme) { return scheme == ClassScheme::Model ? kHard : kInferredHard; }

/// True when the value blocks an actor: hard in a model; hard (observed or inferred) or unknown
/// in a carved model.
[[nodiscard]] inline bool isBlocking(std::uint8_t v, ClassScheme scheme) {
  return scheme == ClassScheme::Model ? v == kHard : (v == kCarvedHard || v == kUnknown || v == kInferredHard);
}
/// True when the value is a hard voxel (a floor can stand on it) in the given scheme: observed or
/// inferred hard in a carved model.
[[nodiscard]] inline bool isHard(std::uint8_t v, ClassScheme scheme) {
  return scheme == ClassScheme::Model ? v == kHard : (v == kCarvedHard || v == kInferredHard);
}
/// True for the carved classes that evidence completion inferred (no beam showed them).
[[nodiscard]] inline bool isInferred(std::uint8_t v) { return v == kInferredTransparent || v == kInferredHard; }
/// A carved value with its inference dropped: inferred transparent -> unknown, inferred hard -> unknown
/// (what the beams alone say).
[[nodiscard]] inline std::uint8_t observedOnly(std::uint8_t v) { return isInferred(v) ? kUnknown : v; }

}  // namespace voxnav
