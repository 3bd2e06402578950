#pragma once
/// \file voxel_scene.h
/// \brief A voxel model as a ray scene: a beam stops at the first blocking voxel it enters,
///        exactly, as the paper's simulation does (hard voxels; hard or unknown in carved models).
///        The distance is where the beam enters that voxel's cell.

#include <memory>

#include <voxnav/core/voxel_class.h>
#include <voxnav/scan/ray_scene.h>

namespace voxnav {

class VoxelScene : public RayScene {
 public:
  /// \param[in] model  the grid (kept by shared pointer); \param[in] scheme its classes; in a
  ///                   carved model unknown voxels stop beams too unless `unknownBlocks` is false.
  VoxelScene(std::shared_ptr<const VoxelModel> model, ClassScheme scheme, bool unknownBlocks = true);
  ~VoxelScene() override;

  void intersect(const RayBatch& rays, RayHits& hits, bool wantNormals, int threads) const override;
  [[nodiscard]] Eigen::AlignedBox3f bounds() const override;
  [[nodiscard]] const char* className() const override { return "VoxelScene"; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxnav
