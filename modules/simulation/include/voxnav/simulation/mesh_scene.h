#pragma once
/// \file mesh_scene.h
/// \brief A triangle mesh as an Embree 3 scene. Embree stays behind the pimpl: this header
///        never includes it, and its device and scene are owned (RAII) by the implementation;
///        Embree errors become std::runtime_error naming MeshScene.

#include <memory>

#include <voxnav/core/triangle_mesh.h>
#include <voxnav/simulation/ray_scene.h>

namespace voxnav {

class MeshScene : public RayScene {
 public:
  /// Builds the Embree scene (BVH) from the mesh; throws std::invalid_argument for an empty mesh.
  explicit MeshScene(const TriangleMesh& mesh);
  ~MeshScene() override;
  MeshScene(const MeshScene&) = delete;
  MeshScene& operator=(const MeshScene&) = delete;

  void intersect(const RayBatch& rays, RayHits& hits, bool wantNormals, int threads) const override;
  [[nodiscard]] Eigen::AlignedBox3f bounds() const override;
  [[nodiscard]] const char* className() const override { return "MeshScene"; }
  [[nodiscard]] std::size_t triangleCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxnav
