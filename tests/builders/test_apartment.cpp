#include <gtest/gtest.h>

#include <string>

#include <voxnav/builders/box_script.h>
#include <voxnav/io/text_file.h>

using namespace voxnav;

namespace {
VoxelModel apartment(BoxProgram* program = nullptr) {
  BoxScriptBuilder b;
  b.setInputFile(std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/apartment.boxes", io::tryReadTextFile);
  VoxelModel m;
  b.compute(m);
  if (program) *program = b.program();
  EXPECT_EQ(b.clippedBoxes(), 0u);
  return m;
}
}  // namespace

TEST(Apartment, HasThePapersGridOf208By240By98FiveCentimetreVoxels) {
  const VoxelModel m = apartment();
  EXPECT_EQ(m.dims(), Eigen::Vector3i(208, 240, 98));
  EXPECT_DOUBLE_EQ(m.geometry().voxelSize, 0.05);
  EXPECT_EQ(m.geometry().origin, Eigen::Vector3d::Zero());
}

TEST(Apartment, HardVoxelCountIsPinned) {
  // Pinned when the dataset was written (datasets/apartment/README.md); a change to the script
  // or to the rasterizer's centre-in-box rule shows up here.
  EXPECT_EQ(apartment().count(kHard), 1001730u);
}

TEST(Apartment, SlabsAndStoreysAreWhereTheReadmeSaysTheyAre) {
  const VoxelModel m = apartment();
  // Hall, ground floor, at (6.5, 5.2): slab voxels z 0-1 (0-0.10 m), air up to 2.30 m (z 46),
  // upper slab z 46-49 (2.30-2.50 m), air above to the roof at 4.70 m (z 94).
  const int x = 130, y = 104;
  EXPECT_EQ(m.at(x, y, 0), kHard);
  EXPECT_EQ(m.at(x, y, 1), kHard);
  for (int z = 2; z < 46; ++z) EXPECT_EQ(m.at(x, y, z), kAir) << z;
  for (int z = 46; z < 50; ++z) EXPECT_EQ(m.at(x, y, z), kHard) << z;
  for (int z = 50; z < 94; ++z) EXPECT_EQ(m.at(x, y, z), kAir) << z;
  EXPECT_EQ(m.at(x, y, 94), kHard);
  EXPECT_EQ(m.at(x, y, 97), kHard);
}

TEST(Apartment, StairsRiseTwentyCentimetresPerStep) {
  const VoxelModel m = apartment();
  // The stairs climb towards -x from x = 4.60 (voxel 92) in steps of 0.25 m (5 voxels) and
  // 0.20 m (4 voxels); sample the middle of each tread at y = 6.0 (voxel 120).
  for (int k = 1; k <= 12; ++k) {
    const int x = 92 - 5 * (k - 1) - 3;
    const int topZ = 2 + 4 * k;  // first air voxel above step k (floor top 0.10 m = voxel 2)
    EXPECT_EQ(m.at(x, 120, topZ - 1), kHard) << "step " << k;
    EXPECT_EQ(m.at(x, 120, topZ), kAir) << "step " << k;
  }
}

TEST(Apartment, EntranceIsOpenToTheOutside) {
  const VoxelModel m = apartment();
  // The door in the east facade: y 4.6-5.6, z 0.10-2.20; the exterior wall voxels x 204-207.
  for (int x = 204; x < 208; ++x) {
    EXPECT_EQ(m.at(x, 102, 2), kAir) << x;
    EXPECT_EQ(m.at(x, 102, 43), kAir) << x;
    EXPECT_EQ(m.at(x, 102, 44), kHard) << x;  // the lintel above 2.20 m
    EXPECT_EQ(m.at(x, 90, 10), kHard) << x;   // the wall beside the door
  }
}
