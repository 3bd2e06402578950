#include <voxnav/core/voxel_class.h>

#include <stdexcept>

namespace voxnav {

const char* classSchemeName(ClassScheme scheme) {
  return scheme == ClassScheme::Model ? "air/hard" : "unknown/transparent/hard/inferred-transparent/inferred-hard";
}

ClassScheme parseClassScheme(const std::string& name) {
  if (name == "air/hard") return ClassScheme::Model;
  if (name == classSchemeName(ClassScheme::Carved) || name == "unknown/transparent/hard") return ClassScheme::Carved;
  throw std::invalid_argument("unknown voxel class scheme '" + name + "' (expected 'air/hard' or '" +
                              classSchemeName(ClassScheme::Carved) + "')");
}

}  // namespace voxnav
