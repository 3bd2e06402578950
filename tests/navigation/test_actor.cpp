#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <voxnav/navigation/actor.h>

using namespace voxnav;

namespace {

/// The message of the std::invalid_argument thrown by f, or "" when none is thrown.
template <typename F>
std::string invalidArgumentMessage(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ActorKernel, PedestrianAtFiveCentimetresIsThePapersKernel) {
  const ActorKernel k = ActorKernel::of(Actor::pedestrian(), 0.05);
  EXPECT_EQ(k.stick, 5);            // 0.25 m
  EXPECT_EQ(k.cylinderHeight, 31);  // 1.55 m
  EXPECT_EQ(k.air(), 36);           // 1.80 m
  EXPECT_EQ(k.layer, 6);            // 0.30 m
  ASSERT_EQ(k.halfWidth.size(), 9u);  // diameter 9 voxels (0.45 m)
  EXPECT_EQ(k.reach(), 4);
  EXPECT_EQ(k.halfWidth[4], 4);  // row dy = 0 spans dx = -4..4
  EXPECT_EQ(k.radius2x4, 81);    // radius 4.5 voxels
  EXPECT_EQ(k.diskArea(), 69);
  EXPECT_EQ(k.taps(), 5 + 31 * 69);
  EXPECT_EQ(k.taps(), 2144);
}

TEST(ActorKernel, PedestrianDiskRowsAreTheDigitalDiskOfRadiusFourAndAHalf) {
  const ActorKernel k = ActorKernel::of(Actor::pedestrian(), 0.05);
  // dx^2 + dy^2 <= 20.25: rows dy = 0..4 have half-widths 4, 4, 4, 3, 2.
  EXPECT_EQ(k.halfWidth, (std::vector<int>{2, 3, 4, 4, 4, 4, 4, 3, 2}));
  for (int dy = -4; dy <= 4; ++dy) {
    const int w = k.halfWidth[static_cast<std::size_t>(dy + 4)];
    for (int dx = -6; dx <= 6; ++dx) EXPECT_EQ(k.inDisk(dx, dy), std::abs(dx) <= w) << dx << "," << dy;
  }
  EXPECT_FALSE(k.inDisk(0, 5));
  EXPECT_TRUE(k.inDisk(0, 4));
  EXPECT_FALSE(k.inDisk(3, 4));  // 9 + 16 = 25 > 20.25
}

TEST(ActorKernel, PedestrianAtTenCentimetresRoundsToNearest) {
  const ActorKernel k = ActorKernel::of(Actor::pedestrian(), 0.10);
  EXPECT_EQ(k.stick, 3);   // 2.5 -> 3 (halves round up)
  EXPECT_EQ(k.air(), 18);  // 1.80 m
  EXPECT_EQ(k.cylinderHeight, 15);
  EXPECT_EQ(k.layer, 3);
  EXPECT_EQ(k.reach(), 2);  // 0.20 m = 2 voxels: diameter 5
  // dx^2 + dy^2 <= 6.25: rows 1, 2, 2, 2, 1 -> 3 + 5 + 5 + 5 + 3 = 21.
  EXPECT_EQ(k.diskArea(), 21);
}

TEST(ActorKernel, OtherPresetsAreValidWithTheirOwnKernels) {
  for (const std::string& name : Actor::presetNames()) {
    const Actor a = Actor::preset(name);
    EXPECT_EQ(a.name, name);
    EXPECT_NO_THROW(a.validate()) << name;
    const ActorKernel k = ActorKernel::of(a, 0.05);
    EXPECT_GT(k.cylinderHeight, 0) << name;
    EXPECT_GT(k.layer, k.stick) << name << ": the layer must reach above a climbable step";
  }
  const ActorKernel w = ActorKernel::of(Actor::wheelchair(), 0.05);
  EXPECT_EQ(w.stick, 1);   // 0.05 m threshold
  EXPECT_EQ(w.air(), 30);  // 1.50 m
  EXPECT_EQ(w.layer, 2);   // 0.10 m
  EXPECT_EQ(w.reach(), 8);  // 0.40 m: diameter 17
  const ActorKernel c = ActorKernel::of(Actor::child(), 0.05);
  EXPECT_EQ(c.stick, 4);
  EXPECT_EQ(c.air(), 24);
  EXPECT_EQ(c.layer, 5);
  EXPECT_EQ(c.reach(), 3);
  // dx^2 + dy^2 <= 12.25: rows 1, 2, 3, 3, 3, 2, 1 -> 37 voxels.
  EXPECT_EQ(c.diskArea(), 37);
  EXPECT_EQ(c.taps(), 4 + 20 * 37);
}

TEST(Actor, UnknownPresetThrows) {
  const std::string msg = invalidArgumentMessage([] { (void)Actor::preset("giraffe"); });
  EXPECT_NE(msg.find("giraffe"), std::string::npos) << msg;
}

TEST(Actor, NonPositiveOrNonFiniteFieldsThrowNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    Actor actor;
    const char* field;
  };
  const std::vector<Case> cases = {
      {{0.0, 0.20, 0.25, 0.30, "a"}, "height"},
      {{-1.8, 0.20, 0.25, 0.30, "a"}, "height"},
      {{nan, 0.20, 0.25, 0.30, "a"}, "height"},
      {{inf, 0.20, 0.25, 0.30, "a"}, "height"},
      {{1.80, -0.1, 0.25, 0.30, "a"}, "clearance"},
      {{1.80, nan, 0.25, 0.30, "a"}, "clearance"},
      {{1.80, 0.20, -0.05, 0.30, "a"}, "step"},
      {{1.80, 0.20, 2.00, 2.10, "a"}, "step"},  // a step above the actor's height
      {{1.80, 0.20, 0.25, 0.0, "a"}, "layer"},
      {{1.80, 0.20, 0.25, -0.3, "a"}, "layer"},
  };
  for (const Case& c : cases) {
    const std::string msg = invalidArgumentMessage([&] { c.actor.validate(); });
    EXPECT_NE(msg.find(c.field), std::string::npos) << "expected an error naming '" << c.field << "', got '" << msg << "'";
    EXPECT_FALSE(invalidArgumentMessage([&] { (void)ActorKernel::of(c.actor, 0.05); }).empty()) << c.field;
  }
}

TEST(Actor, LayerNotAboveTheStepThrows) {
  // actor.h: "layerThickness ... > maxStep" and validate() "throws ... (non-positive, or layer <= step)".
  // A layer no thicker than the step cannot join the layers of two floors a climbable step apart.
  const Actor equal{1.80, 0.20, 0.25, 0.25, "equal"};
  const Actor thinner{1.80, 0.20, 0.25, 0.10, "thinner"};
  EXPECT_THROW(equal.validate(), std::invalid_argument);
  EXPECT_THROW(thinner.validate(), std::invalid_argument);
}

TEST(ActorKernel, DegenerateKernelOrVoxelSizeThrows) {
  // 0.26 m tall with 0.25 m steps: 5 voxels of air and a stick of 5 leave no cylinder at 5 cm.
  const Actor tiny{0.26, 0.20, 0.25, 0.30, "tiny"};
  EXPECT_NO_THROW(tiny.validate());
  EXPECT_THROW((void)ActorKernel::of(tiny, 0.05), std::invalid_argument);
  EXPECT_THROW((void)ActorKernel::of(Actor::pedestrian(), 0.0), std::invalid_argument);
  EXPECT_THROW((void)ActorKernel::of(Actor::pedestrian(), -0.05), std::invalid_argument);
}

TEST(ActorKernel, ZeroClearanceIsTheAxisOnly) {
  const ActorKernel k = ActorKernel::of({1.80, 0.0, 0.25, 0.30, "pole"}, 0.05);
  EXPECT_EQ(k.reach(), 0);
  EXPECT_EQ(k.diskArea(), 1);
  EXPECT_EQ(k.taps(), 36);
}
