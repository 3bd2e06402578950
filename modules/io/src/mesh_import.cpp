// Triangle meshes from files, through assimp.
//
// assimp (Open Asset Import Library, 5.2) parses some forty formats into an aiScene: a node
// hierarchy whose nodes reference meshes in local coordinates. Asking for
// aiProcess_PreTransformVertices bakes every node transform into the vertices, so the meshes
// are in the file's world frame and can be concatenated. aiProcess_Triangulate splits polygons
// (IFC walls, OBJ quads). aiProcess_RemoveComponent drops normals, texture coordinates,
// colours and the like before aiProcess_JoinIdenticalVertices runs, so vertices that differ only
// in those attributes (the three copies of a cube corner an STL file holds, one per face) are
// joined: a closed cube reads as 8 vertices and 12 triangles. aiProcess_SortByPType with
// AI_CONFIG_PP_SBP_REMOVE discards point and line primitives; any remaining non-triangle face is
// skipped here too.
//
// Units and axes are left as assimp gives them (a scale and a y-up option convert), except that
// the formats assimp delivers y up (glTF by specification; IFC and Collada, which assimp rotates
// to its own y-up convention) are turned z up by default (mesh_import.h).
//
// Cost: assimp's parse and post-processing (roughly linear in the file's size; IFC's geometry
// generation is the slow one), then one pass over the vertices and faces; the mesh is held twice
// (assimp's scene and ours) until the importer is destroyed at the end of readMesh.

#include <voxnav/io/mesh_import.h>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <voxnav/core/errors.h>

namespace voxnav::io {

namespace {
std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}
}  // namespace

TriangleMesh readMesh(const std::string& path, const MeshImportOptions& options) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale)) {
    throw std::invalid_argument("readMesh: scale must be finite and > 0, got " + std::to_string(options.scale));
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not a mesh file");

  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS | aiComponent_COLORS |
                                  aiComponent_TEXCOORDS | aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                  aiComponent_TEXTURES | aiComponent_LIGHTS | aiComponent_CAMERAS |
                                  aiComponent_MATERIALS);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                         aiProcess_RemoveComponent | aiProcess_SortByPType;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(path, flags);
  } catch (const std::exception& e) {  // assimp normally reports through GetErrorString, but may throw
    throw InputError(path, std::string("cannot read the mesh: ") + e.what());
  }
  if (scene == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown error";
    throw InputError(path, "cannot read the mesh (assimp: " + why + ")");
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 && scene->mNumMeshes == 0) {
    throw InputError(path, "the file holds no mesh (assimp read an incomplete scene)");
  }

  const std::string ext = lowerExtension(path);
  const bool yUp = options.up == MeshUpAxis::Y ||
                   (options.up == MeshUpAxis::Auto && (ext == ".gltf" || ext == ".glb" || ext == ".ifc" || ext == ".dae"));
  double s = options.scale;
  if (options.fileUnits && ext == ".fbx" && scene->mMetaData != nullptr) {
    // FBX: UnitScaleFactor is centimetres per file unit (1 for a file in cm, 100 in m); assimp
    // stores it as float or double depending on the writer.
    float f = 0.0f;
    double d = 0.0;
    if (scene->mMetaData->Get("UnitScaleFactor", f) && f > 0.0f) s *= static_cast<double>(f) / 100.0;
    else if (scene->mMetaData->Get("UnitScaleFactor", d) && d > 0.0) s *= d / 100.0;
  }
  TriangleMesh mesh;
  std::size_t vertexTotal = 0, faceTotal = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    vertexTotal += scene->mMeshes[m]->mNumVertices;
    faceTotal += scene->mMeshes[m]->mNumFaces;
  }
  if (vertexTotal > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw InputError(path, "the mesh has more than 2^31 - 1 vertices");
  }
  mesh.vertices.reserve(vertexTotal);
  mesh.triangles.reserve(faceTotal);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      const double x = p.x * s, y = p.y * s, z = p.z * s;
      if (yUp) {
        mesh.vertices.emplace_back(static_cast<float>(x), static_cast<float>(-z), static_cast<float>(y));
      } else {
        mesh.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
      }
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) throw InputError(path, "the mesh has a vertex with a non-finite coordinate");
  }
  if (mesh.triangles.empty()) {
    throw InputError(path, "the file holds no triangles (" + std::to_string(scene->mNumMeshes) + " meshes, " +
                               std::to_string(vertexTotal) + " vertices)");
  }
  return mesh;
}

std::string meshImportExtensions() {
  Assimp::Importer importer;
  std::string list;
  importer.GetExtensionList(list);  // "*.3ds;*.obj;..."
  std::string out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i] == '*') continue;
    out += list[i] == ';' ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(list[i])));
  }
  return out;
}

}  // namespace voxnav::io
