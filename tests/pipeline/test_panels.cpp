#include <gtest/gtest.h>

#include <voxnav/pipeline/panels.h>

#include "worlds.h"

using namespace voxnav;

TEST(RenderPanels, GivesTheImagesOfSequentialCallsInPanelOrder) {
  VoxelModel m = test::room();
  test::box(m, {10, 5, 1}, {12, 15, 20});  // a wall, so the views differ
  ObliqueView v;
  v.width = 300;
  ObliqueView cut = v;
  cut.maxZ = 1.0;
  PlanView plan;
  const std::vector<pipeline::Panel> panels = {pipeline::Panel::obliqueView(v), pipeline::Panel::planCut(1.0, plan),
                                               pipeline::Panel::obliqueView(cut)};
  for (int threads : {1, 3}) {
    const std::vector<Image> images = pipeline::renderPanels(m, ClassScheme::Model, panels, threads);
    ASSERT_EQ(images.size(), 3u);
    EXPECT_EQ(images[0].pixels, renderOblique(m, ClassScheme::Model, v).pixels);
    EXPECT_EQ(images[1].pixels, renderPlanCut(m, ClassScheme::Model, 1.0, plan).pixels);
    EXPECT_EQ(images[2].pixels, renderOblique(m, ClassScheme::Model, cut).pixels);
  }
}

TEST(RenderPanels, NoPanelsNoImages) {
  EXPECT_TRUE(pipeline::renderPanels(test::room(), ClassScheme::Model, {}).empty());
}
