// Candidate stations (candidates.h): lattice points on the navigable floor, one per floor level,
// dropped for headroom and clearance.

#include <gtest/gtest.h>

#include "planning_worlds.h"

namespace voxnav {
namespace {

using test::PlanWorld;

// A room of 4 x 3 m inside (x 0.5..4.5, y 0.5..3.5) in a 5 x 4 m grid, open at the top; walls
// 0.2 m thick (too narrow for the pedestrian to stand on their tops).
const char* kRoom =
    "grid(size = (5, 4, 3), voxel = 10cm)\n"
    "add box((0.3, 0.3, 0), (4.7, 3.7, 2.8))\n"
    "sub box((0.5, 0.5, 0.1), (4.5, 3.5, 2.8))\n";

TEST(CandidateGenerator, LatticePointsOnTheNavigableFloor) {
  // A 1 m lattice centred on the 5 x 4 m footprint: x 0.5 .. 4.5, y 0.5 .. 3.5 (20 points). Those
  // on the walls' faces (x 0.5 or 4.5, y 0.5 or 3.5) stand 5 cm from a wall, off the pedestrian's
  // floor; the 3 x 2 inside remain, their scanners 1.5 m above the slab's top (0.1 m) at the centre
  // of the voxel layer 1.6 .. 1.7 m: 1.65 m.
  PlanWorld w(kRoom);
  const CandidateSet c = w.candidates(1.0);
  EXPECT_EQ(c.latticePoints, 20u);
  ASSERT_EQ(c.stations.size(), 6u);
  for (const Station& s : c.stations) {
    EXPECT_NEAR(s.pose.position.z(), 1.65, 1e-9);
    EXPECT_NEAR(std::fmod(s.pose.position.x() - 0.05, 1.0), 0.5, 1e-9);
  }
}

TEST(CandidateGenerator, ClearanceDropsACandidateNextToAPillar) {
  // A pillar on voxels x 18-19 (1.8 .. 2.0 m), y 14-16: its nearest voxel centre (1.85) is 0.30 m
  // from the lattice point's voxel centre (1.55, 1.55). Clearance 0.30 drops it, 0.25 keeps it; the
  // pedestrian's own clearance (2.5 voxels) leaves the voxel on the floor.
  const std::string script = std::string(kRoom) + "add box((1.8, 1.4, 0.1), (2.0, 1.7, 2.8))\n";
  PlanWorld w(script);
  const CandidateSet tight = w.candidates(1.0, 0.30);
  EXPECT_EQ(tight.stations.size(), 5u);
  EXPECT_EQ(tight.droppedClearance, 1u);
  const CandidateSet loose = w.candidates(1.0, 0.25);
  EXPECT_EQ(loose.stations.size(), 6u);
  EXPECT_EQ(loose.droppedClearance, 0u);
}

TEST(CandidateGenerator, BothStoreysGetCandidatesAndTheCeilingDropsTallOnes) {
  // Two storeys: slabs 0 .. 0.1 and 2.6 .. 2.7, the upper room open at the top. Every inner lattice
  // column has two floor levels: 12 candidates. A scanner 2.6 m above the ground floor stands in the
  // upper slab (2.7 .. 2.8 is its voxel): the 6 ground candidates are dropped for headroom. Both
  // rooms (9.4 m^2 of pedestrian floor each) are kept, the wall tops (a 3.1 m^2 ring) are not.
  const std::string script =
      "grid(size = (5, 4, 5.4), voxel = 10cm)\n"
      "add box((0.3, 0.3, 0), (4.7, 3.7, 5.2))\n"
      "sub box((0.5, 0.5, 0.1), (4.5, 3.5, 2.6))\n"
      "sub box((0.5, 0.5, 2.7), (4.5, 3.5, 5.2))\n";
  PlanWorld w(script, {}, 5.0);
  const CandidateSet c = w.candidates(1.0);
  EXPECT_EQ(c.stations.size(), 12u);
  std::size_t upper = 0;
  for (const Station& s : c.stations) upper += s.pose.position.z() > 3.0;
  EXPECT_EQ(upper, 6u);
  const CandidateSet tall = w.candidates(1.0, 0.3, 2.6);
  EXPECT_EQ(tall.stations.size(), 6u);
  EXPECT_EQ(tall.droppedHeadroom, 6u);
}

TEST(CandidateGenerator, BadParameterNamesClassAndParameter) {
  PlanWorld w(kRoom);
  CandidateGenerator gen;
  EXPECT_THROW(gen.validate(), std::logic_error);
  gen.setInputModel(*w.model);
  gen.setInputSpace(w.space);
  gen.setSpacing(-1.0);
  try {
    gen.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("CandidateGenerator: parameter 'spacing'"), std::string::npos) << e.what();
  }
  gen.setSpacing(1.0);
  gen.setScannerHeight(0.0);
  try {
    gen.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("CandidateGenerator: parameter 'scannerHeight'"), std::string::npos) << e.what();
  }
}

TEST(CandidateGenerator, CountDerivesTheSpacing) {
  PlanWorld w(kRoom);
  CandidateGenerator gen;
  gen.setInputModel(*w.model);
  gen.setInputSpace(w.space);
  gen.setCount(12);
  CandidateSet c;
  gen.compute(c);
  EXPECT_GT(c.spacing, 0.0);
  EXPECT_NEAR(static_cast<double>(c.stations.size()), 12.0, 3.0);
}

}  // namespace
}  // namespace voxnav
