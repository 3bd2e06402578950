#include "render_inputs.h"

#include <voxnav/core/errors.h>
#include <voxnav/io/nrrd.h>

namespace voxnav::cli {
namespace {

void requireSameGeometry(const GridGeometry& model, const GridGeometry& other, const std::string& path) {
  if (other.dims != model.dims || (other.origin - model.origin).norm() > 1e-6 * model.voxelSize ||
      std::abs(other.voxelSize - model.voxelSize) > 1e-9 * model.voxelSize) {
    throw InputError(path, "its grid (" + other.describe() + ") differs from the model's (" + model.describe() + ")");
  }
}

template <typename T>
DenseGrid<std::uint32_t> widen(const DenseGrid<T>& g) {
  DenseGrid<std::uint32_t> out(g.geometry(), 0u);
  for (std::size_t i = 0; i < g.size(); ++i) out[i] = g[i];
  return out;
}

}  // namespace

VoxelColouring RenderInputs::colouring() const {
  VoxelColouring c;
  if (labels) c.labels = &*labels;
  if (field) c.field = &*field;
  c.fieldName = fieldName;
  return c;
}

RenderInputs loadRenderInputs(const GridGeometry& model, const std::string& labelsPath, const std::string& fieldPath) {
  RenderInputs r;
  if (!labelsPath.empty()) {
    const io::NrrdInfo info = io::readNrrdInfo(labelsPath);
    requireSameGeometry(model, info.geometry, labelsPath);
    switch (info.type) {
      case io::ScalarType::UInt8: r.labels = widen(io::readNrrd<std::uint8_t>(labelsPath)); break;
      case io::ScalarType::UInt16: r.labels = widen(io::readNrrd<std::uint16_t>(labelsPath)); break;
      case io::ScalarType::UInt32: r.labels = io::readNrrd<std::uint32_t>(labelsPath); break;
      case io::ScalarType::Float32: throw InputError(labelsPath, "labels must be an integer grid, this is float32");
    }
  }
  if (!fieldPath.empty()) {
    std::map<std::string, std::string> kv;
    r.field = io::readNrrd<float>(fieldPath, &kv);
    requireSameGeometry(model, r.field->geometry(), fieldPath);
    if (auto it = kv.find("voxnav_field"); it != kv.end()) r.fieldName = it->second;
  }
  return r;
}

}  // namespace voxnav::cli
