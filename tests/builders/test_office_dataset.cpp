// The office dataset (datasets/office/): the committed plans are exactly what its generator
// draws, and the floor plan builder turns them into the building the README describes.

#include <gtest/gtest.h>

#include "../common/text_files.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <voxnav/builders/floorplan.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/text_file.h>

#include "../common/temp_dir.h"
#include "office_plans.h"

using namespace voxnav;
using voxnav::test::readText;
using voxnav::test::TempDir;
using voxnav::test::writeText;

namespace {

const std::string kDir = std::string(VOXNAV_SOURCE_DIR) + "/datasets/office/";


/// Number of pixels where two images differ (all of them when the sizes differ).
std::size_t differingPixels(const office::PlanImage& a, const office::PlanImage& b) {
  if (a.width != b.width || a.height != b.height) return std::max(a.pixels.size(), b.pixels.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) n += a.pixels[i] != b.pixels[i] ? 1 : 0;
  return n;
}

/// The committed office at the config's downscale, built once for the tests below.
const VoxelModel& officeModel() {
  static const VoxelModel model = [] {
    FloorplanBuilder b;
    b.setInputFile(kDir + office::kConfigFile, io::tryReadTextFile);
    b.setImageReader(io::readGreyImage);
    VoxelModel m;
    b.compute(m);
    return m;
  }();
  return model;
}

int vox(double m) { return static_cast<int>(std::floor(m / office::kVoxelSize)); }
/// The voxel boundary of height h (m): what the builder rounds heights to.
int level(double h) { return static_cast<int>(std::lround(h / office::kVoxelSize)); }
/// Index of the lowest air voxel above z0 in column (x, y), or nz.
int firstAir(const VoxelModel& m, int x, int y, int z0) {
  int z = z0;
  while (z < m.dims().z() && m.at(x, y, z) == kHard) ++z;
  return z;
}

}  // namespace

TEST(OfficeDataset, CommittedImagesAndConfigAreExactlyWhatTheGeneratorDraws) {
  const office::OfficePlans plans = office::drawOfficePlans();
  ASSERT_EQ(plans.images.size(), 7u);
  for (const office::PlanImage& drawn : plans.images) {
    const office::PlanImage committed = office::readPlanImage(kDir + drawn.file);
    EXPECT_EQ(committed.width, office::kWidthPx) << drawn.file;
    EXPECT_EQ(committed.height, office::kHeightPx) << drawn.file;
    EXPECT_EQ(differingPixels(drawn, committed), 0u)
        << drawn.file << " differs from what make_office_plans draws: run `make_office_plans datasets/office`";
  }
  EXPECT_EQ(readText(kDir + office::kConfigFile), plans.config);
}

TEST(OfficeDataset, WrittenFilesReadBackAsDrawnAndLeaveNoTemporaries) {
  TempDir dir;
  const std::vector<std::string> files = office::writeOfficePlans(dir.file("plans"));
  ASSERT_EQ(files.size(), 8u);
  EXPECT_EQ(files.back(), office::kConfigFile);
  const office::OfficePlans plans = office::drawOfficePlans();
  for (const office::PlanImage& drawn : plans.images) {
    EXPECT_EQ(differingPixels(drawn, office::readPlanImage(dir.file("plans/" + drawn.file))), 0u) << drawn.file;
  }
  EXPECT_EQ(readText(dir.file("plans/office.json")), plans.config);
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path() / "plans")) entries += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(entries, 8u);
}

TEST(OfficeDataset, SlabImagesHoldOnlyBlackWhiteAndTheFifteenTreadLevels) {
  const office::OfficePlans plans = office::drawOfficePlans();
  for (std::size_t i = 0; i < 4; ++i) {
    std::set<int> levels(plans.images[i].pixels.begin(), plans.images[i].pixels.end());
    std::set<int> expected = {0, 255};
    if (i < 2) {
      for (int k = 1; k <= 15; ++k) expected.insert(16 * k);  // ground and second slab carry a stair
    }
    EXPECT_EQ(levels, expected) << plans.images[i].file;
  }
}

TEST(OfficeDataset, ModelHasThePapersGridOf519By674By196VoxelsOf4572Micrometres) {
  const VoxelModel& m = officeModel();
  EXPECT_EQ(m.dims(), Eigen::Vector3i(519, 674, 196));
  EXPECT_NEAR(m.geometry().voxelSize, 0.04572, 1e-12);
  EXPECT_NEAR(m.geometry().origin.norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.geometry().extent().z(), office::officeFacts().roofTop, 1e-9);
}

TEST(OfficeDataset, SlabsAndStoreysAreWhereTheFactsSayInAnOfficeRoom) {
  // South-west office on the ground floor at (3, 4) m: slab voxels 0-6 (0-0.32 m), air up to
  // the second floor slab at 2.88 m (voxel 63), slab 63-69, and so on up to the roof 189-195.
  const VoxelModel& m = officeModel();
  const int x = vox(3.0), y = vox(4.0);
  const int bounds[] = {0, 7, 63, 70, 126, 133, 189, 196};
  for (int i = 0; i + 1 < 8; ++i) {
    for (int z = bounds[i]; z < bounds[i + 1]; ++z) {
      ASSERT_EQ(m.at(x, y, z), i % 2 == 0 ? kHard : kAir) << "z " << z;
    }
  }
  const auto& f = office::officeFacts();
  for (std::size_t s = 0; s < 3; ++s) EXPECT_EQ(level(f.storeys[s].floorZ), bounds[2 * s + 1]);
}

TEST(OfficeDataset, ElevatorShaftIsOpenFromTheBottomOfTheGridToTheTopOfTheRoof) {
  const VoxelModel& m = officeModel();
  const office::Box2& hole = office::officeFacts().elevatorHole;
  std::size_t hard = 0;
  for (int y = vox(hole.y0) ; y < vox(hole.y1); ++y) {
    for (int x = vox(hole.x0); x < vox(hole.x1); ++x) {
      for (int z = 0; z < m.dims().z(); ++z) hard += m.at(x, y, z) == kHard ? 1 : 0;
    }
  }
  EXPECT_EQ(hard, 0u);
  // Its walls stand just outside the hole on every storey.
  const int y = vox(0.5 * (hole.y0 + hole.y1));
  EXPECT_EQ(m.at(vox(hole.x0) - 1, y, 30), kHard);
  EXPECT_EQ(m.at(vox(hole.x1), y, 100), kHard);
}

TEST(OfficeDataset, EveryTreadOfBothStairsRisesByARoundedRiserOf18Centimetres) {
  const VoxelModel& m = officeModel();
  for (const office::Stair& st : office::officeFacts().stairs) {
    const double slabTop = office::officeFacts().storeys[static_cast<std::size_t>(st.fromStorey)].floorZ;
    const int x = vox(0.5 * (st.run.x0 + st.run.x1));
    int previous = level(slabTop);
    for (int k = 1; k < st.risers; ++k) {
      // Tread k's middle, counted from the foot.
      const double along = (k - 0.5) * st.tread;
      const double y = st.climbsNorth ? st.run.y0 + along : st.run.y1 - along;
      const int top = firstAir(m, x, vox(y), level(slabTop) - 1);
      EXPECT_EQ(top, level(slabTop + st.riser * k)) << st.name << " tread " << k;
      EXPECT_GE(top - previous, 3) << st.name << " tread " << k;  // 0.137-0.183 m risers
      EXPECT_LE(top - previous, 4) << st.name << " tread " << k;
      previous = top;
    }
    // The last riser ends on the upper floor, 2.88 m above the foot.
    EXPECT_EQ(level(slabTop + st.riser * st.risers) - previous, 4) << st.name;
    // Above the treads the slab of the upper storey is open: air from the tread to the next slab.
    const double y = st.climbsNorth ? st.run.y1 - 0.5 * st.tread : st.run.y0 + 0.5 * st.tread;
    const int top = firstAir(m, x, vox(y), level(slabTop) - 1);
    for (int z = top; z < level(slabTop + 2 * 2.88) - 7; ++z) ASSERT_EQ(m.at(x, vox(y), z), kAir) << st.name << " z " << z;
  }
}

TEST(OfficeDataset, BothExitDoorsAreOpenFromTheGroundFloorToTheSecondFloorSlab) {
  const VoxelModel& m = officeModel();
  const auto& f = office::officeFacts();
  for (const office::Exit* e : {&f.mainEntrance, &f.emergencyExit}) {
    const int x = vox(e->point[0]), y = vox(e->point[1]);
    EXPECT_EQ(level(e->point[2]), 7) << e->name;
    EXPECT_EQ(m.at(x, y, 6), kHard) << e->name;  // the slab runs under the door
    for (int z = 7; z < 63; ++z) ASSERT_EQ(m.at(x, y, z), kAir) << e->name << " z " << z;
    EXPECT_EQ(m.at(x, y, 63), kHard) << e->name;
  }
  // The walls beside the main entrance are solid at the same heights.
  EXPECT_EQ(m.at(vox(f.mainEntrance.door.x0) - 1, vox(f.mainEntrance.point[1]), 30), kHard);
  EXPECT_EQ(m.at(vox(f.mainEntrance.door.x1) + 1, vox(f.mainEntrance.point[1]), 30), kHard);
}

TEST(OfficeDataset, HardVoxelCountIsPinned) {
  // Pinned when the dataset was made (datasets/office/README.md): a change to the plans or to the
  // builder's pixel-to-voxel rules shows up here.
  EXPECT_EQ(officeModel().count(kHard), 13662533u);
}
