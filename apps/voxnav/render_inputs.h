#pragma once
/// \file render_inputs.h
/// \brief Label and field grids read for colouring a render, checked against the model.

#include <optional>
#include <string>

#include <voxnav/core/dense_grid.h>
#include <voxnav/render/colouring.h>

namespace voxnav::cli {

struct RenderInputs {
  std::optional<DenseGrid<std::uint32_t>> labels;
  std::optional<DenseGrid<float>> field;
  std::string fieldName;
  /// A colouring that points into this object (keep it alive while rendering).
  [[nodiscard]] VoxelColouring colouring() const;
};

/// Reads the label file (any integer NRRD type, widened to uint32) and the float32 field file;
/// empty paths are skipped. Throws InputError naming a file whose geometry differs from `model`.
[[nodiscard]] RenderInputs loadRenderInputs(const GridGeometry& model, const std::string& labelsPath,
                                            const std::string& fieldPath);

}  // namespace voxnav::cli
