#pragma once
/// \file voxel_class.h
/// \brief The meaning of voxel values in models.
///
/// A *model* (built from boxes, floor plans or meshes) is a DenseGrid<uint8_t> of ModelClass.
/// A *carved* model (reconstructed from scans) is a DenseGrid<uint8_t> of CarvedClass.
/// The numeric values are part of the file format (NRRD key `voxnav_classes`) and never change.

#include <cstdint>
#include <string>

#include <voxnav/core/dense_grid.h>

namespace voxnav {

enum class ModelClass : std::uint8_t { Air = 0, Hard = 1 };
enum class CarvedClass : std::uint8_t { Unknown = 0, Transparent = 1, Hard = 2 };

constexpr std::uint8_t kAir = static_cast<std::uint8_t>(ModelClass::Air);
constexpr std::uint8_t kHard = static_cast<std::uint8_t>(ModelClass::Hard);
constexpr std::uint8_t kUnknown = static_cast<std::uint8_t>(CarvedClass::Unknown);
constexpr std::uint8_t kTransparent = static_cast<std::uint8_t>(CarvedClass::Transparent);
constexpr std::uint8_t kCarvedHard = static_cast<std::uint8_t>(CarvedClass::Hard);

/// Which class scheme a grid's values follow.
enum class ClassScheme { Model, Carved };

/// A model: 0 air, 1 hard.
using VoxelModel = DenseGrid<std::uint8_t>;

/// "air/hard" or "unknown/transparent/hard": the value of the NRRD key voxnav_classes.
[[nodiscard]] const char* classSchemeName(ClassScheme scheme);
/// Inverse of classSchemeName; throws std::invalid_argument for other strings.
[[nodiscard]] ClassScheme parseClassScheme(const std::string& name);

/// True when the value blocks an actor: hard in a model; hard or unknown in a carved model.
[[nodiscard]] inline bool isBlocking(std::uint8_t v, ClassScheme scheme) {
  return scheme == ClassScheme::Model ? v == kHard : (v == kCarvedHard || v == kUnknown);
}
/// True when the value is a hard (observed solid) voxel in the given scheme.
[[nodiscard]] inline bool isHard(std::uint8_t v, ClassScheme scheme) {
  return scheme == ClassScheme::Model ? v == kHard : v == kCarvedHard;
}

}  // namespace voxnav
