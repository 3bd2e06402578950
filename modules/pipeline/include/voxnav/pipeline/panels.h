#pragma once
/// \file panels.h
/// \brief A batch of pictures of one model rendered on all cores: the demos' figures are rows of
///        such panels (one per storey), composed by composeRows() (render/compose.h).

#include <vector>

#include <voxnav/core/voxel_class.h>
#include <voxnav/render/colouring.h>
#include <voxnav/core/image.h>
#include <voxnav/render/oblique.h>
#include <voxnav/render/plan.h>

namespace voxnav::pipeline {

/// One picture of the model: an oblique cut-away (renderOblique) or a horizontal cut
/// (renderPlanCut at planZ metres). The colouring's grids are borrowed until renderPanels returns.
struct Panel {
  enum class Kind { Oblique, PlanCut };
  Kind kind = Kind::Oblique;
  ObliqueView oblique;  ///< Kind::Oblique
  PlanView plan;        ///< Kind::PlanCut
  double planZ = 0.0;   ///< Kind::PlanCut: the cut's height (m, world z)
  VoxelColouring colours;
  Overlay overlay;

  [[nodiscard]] static Panel obliqueView(const ObliqueView& v, const VoxelColouring& c = {}, const Overlay& o = {}) {
    Panel p;
    p.oblique = v;
    p.colours = c;
    p.overlay = o;
    return p;
  }
  [[nodiscard]] static Panel planCut(double z, const PlanView& v, const VoxelColouring& c = {}, const Overlay& o = {}) {
    Panel p;
    p.kind = Kind::PlanCut;
    p.planZ = z;
    p.plan = v;
    p.colours = c;
    p.overlay = o;
    return p;
  }
};

/// Renders every panel of `model`, results in panel order. The renderers are single-threaded and
/// share only read-only inputs, so the panels run in parallel (core/parallel.h, one panel per
/// task) and each image is the one a sequential call would give. The first exception (e.g.
/// MemoryLimitError) is rethrown once all threads have stopped.
/// \param[in] threads 0: every hardware thread.
[[nodiscard]] std::vector<Image> renderPanels(const VoxelModel& model, ClassScheme scheme, const std::vector<Panel>& panels,
                                              int threads = 0);

}  // namespace voxnav::pipeline
