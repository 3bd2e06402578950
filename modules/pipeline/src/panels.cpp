// Panels rendered by parallelFor, one task per panel: the panels are few (3-6) and unequal, so
// fixed chunks would idle cores. O(sum of the panels' render costs / cores).

#include <voxnav/pipeline/panels.h>

#include <voxnav/core/parallel.h>

namespace voxnav::pipeline {

std::vector<Image> renderPanels(const VoxelModel& model, ClassScheme scheme, const std::vector<Panel>& panels, int threads) {
  std::vector<Image> out(panels.size());
  detail::parallelFor(panels.size(), threads, [&](std::size_t i) {
    const Panel& p = panels[i];
    out[i] = p.kind == Panel::Kind::PlanCut ? renderPlanCut(model, scheme, p.planZ, p.plan, p.colours, p.overlay)
                                            : renderOblique(model, scheme, p.oblique, p.colours, p.overlay);
  });
  return out;
}

}  // namespace voxnav::pipeline
