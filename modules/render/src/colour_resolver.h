#pragma once
// Internal to the render module: the colour of each voxel under a VoxelColouring, validated once
// per render, with lookups cheap enough for a per-pixel pass.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <voxnav/core/grid_geometry.h>
#include <voxnav/render/colouring.h>

#include "layout.h"

namespace voxnav::detail {

class ColourResolver {
 public:
  /// Throws std::invalid_argument naming `who` when a colouring grid's dims differ from
  /// `geometry`'s, or the field range is inverted.
  ColourResolver(const VoxelColouring& colouring, const GridGeometry& geometry, const char* who);

  /// True when voxel i has a label != 0 or a finite field value.
  [[nodiscard]] bool coloured(std::size_t i) const {
    return (labels_ != nullptr && labels_[i] != 0) || (field_ != nullptr && std::isfinite(field_[i]));
  }
  /// Precondition: coloured(i).
  [[nodiscard]] Rgb colour(std::size_t i) const {
    if (labels_ != nullptr && labels_[i] != 0) return labelColour(labels_[i]);
    return fieldColour(field_[i]);
  }
  [[nodiscard]] Rgb labelColour(std::uint32_t label) const;
  [[nodiscard]] Rgb fieldColour(float value) const;
  [[nodiscard]] bool active() const { return labels_ != nullptr || field_ != nullptr; }

  /// Adds the colouring's colour bar (field) and named label swatches.
  void addLegend(Legend& legend) const;

 private:
  const VoxelColouring& colouring_;
  const std::uint32_t* labels_ = nullptr;
  const float* field_ = nullptr;
  double lo_ = 0, hi_ = 1;
  const std::array<Rgb, 256>* table_ = nullptr;
  std::vector<Rgb> lut_;  // colours of labels < lut_.size()
};

}  // namespace voxnav::detail
