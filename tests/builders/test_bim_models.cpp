// Models from IFC: a two-storey box house written here in IFC2X3 and IFC4 voxelizes to exactly
// its boxes, with both storeys navigable and joined by the stair; the real duplex
// (../shared/data/ifc/duplex.ifc) end to end: both storeys navigable and joined, a distance field
// from the entrance doors that reaches the upper storey, routes from both storeys.

#include <voxnav/builders/bim_elements.h>
#include <voxnav/builders/mesh_voxelizer.h>
#include <voxnav/io/ifc_import.h>
#include <voxnav/navigation/distance_field.h>
#include <voxnav/navigation/navigable_space.h>
#include <voxnav/navigation/routes.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../common/ifc_house.h"
#include "../common/temp_dir.h"

namespace voxnav {
namespace {

using test::IfcHouseParams;
using test::IfcSchema;

io::IfcModel readSolid(const std::string& path, DoorPolicy doors = DoorPolicy::Open) {
  BimElementFilter filter;
  filter.doors = doors;
  io::IfcReadOptions options;
  options.mesh = [filter](const std::string& base, const std::string& own) { return filter.solid(base, own); };
  return io::readIfc(path, options);
}

struct Box {
  Eigen::Vector3d lo, hi;
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() > lo.array()).all() && (p.array() < hi.array()).all();
  }
};

/// The house's solid boxes as ifc_house.h states them (world metres), and its holes.
void houseBoxes(const IfcHouseParams& p, std::vector<Box>& solid, std::vector<Box>& holes) {
  const Eigen::Vector3d o(p.originX, p.originY, 0.0);
  const double t = p.wallThickness, h = p.storeyHeight, L = p.length, W = p.width;
  for (int s = 0; s < 2; ++s) {
    const double z0 = s * h;
    solid.push_back({o + Eigen::Vector3d(0, 0, z0), o + Eigen::Vector3d(L, t, z0 + h)});          // south
    solid.push_back({o + Eigen::Vector3d(0, W - t, z0), o + Eigen::Vector3d(L, W, z0 + h)});      // north
    solid.push_back({o + Eigen::Vector3d(0, t, z0), o + Eigen::Vector3d(t, W - t, z0 + h)});      // west
    solid.push_back({o + Eigen::Vector3d(L - t, t, z0), o + Eigen::Vector3d(L, W - t, z0 + h)});  // east
    solid.push_back({o + Eigen::Vector3d(0, 0, z0 - p.slabThickness), o + Eigen::Vector3d(L, W, z0)});  // slab
  }
  for (int i = 0; i < p.steps; ++i) {
    solid.push_back({o + Eigen::Vector3d(p.stairX + i * p.tread, p.stairY, 0),
                     o + Eigen::Vector3d(p.stairX + (i + 1) * p.tread, p.stairY + p.stairWidth, (i + 1) * h / p.steps)});
  }
  holes.push_back({o + Eigen::Vector3d(p.doorX, -0.01, 0), o + Eigen::Vector3d(p.doorX + p.doorWidth, t + 0.01, p.doorHeight)});
}

/// The top (m) of floor voxel v: where one stands.
double floorTop(const GridGeometry& g, const Eigen::Vector3i& v) { return g.origin.z() + (v.z() + 1) * g.voxelSize; }

class BimHouse : public ::testing::TestWithParam<IfcSchema> {};

INSTANTIATE_TEST_SUITE_P(Bim, BimHouse, ::testing::Values(IfcSchema::Ifc2x3, IfcSchema::Ifc4),
                         [](const auto& param) { return param.param == IfcSchema::Ifc2x3 ? "IFC2X3" : "IFC4"; });

TEST_P(BimHouse, VoxelizesToExactlyItsBoxesWithStoreysNamed) {
  test::TempDir dir;
  const IfcHouseParams p;
  std::ofstream(dir.file("house.ifc")) << test::ifcBoxHouse(GetParam(), p);
  const io::IfcModel ifc = readSolid(dir.file("house.ifc"));
  ASSERT_EQ(ifc.storeys.size(), 2u);
  EXPECT_EQ(ifc.storeys[0].name, "Ground floor");
  EXPECT_EQ(ifc.storeys[1].name, "First floor");
  EXPECT_NEAR(ifc.storeys[1].elevation, p.storeyHeight, 1e-9);

  MeshVoxelizer voxelizer;
  const TriangleMesh mesh = io::mergedMesh(ifc);
  voxelizer.setInputMesh(mesh);
  voxelizer.setVoxelSize(0.05);
  VoxelModel model;
  voxelizer.compute(model);
  EXPECT_EQ(voxelizer.stats().unclosedColumns, 0u);
  // Every coordinate of the house is a multiple of 5 cm: the model is exactly the voxels whose
  // centres lie in a solid box and in no hole (doors open: the doorway is air).
  std::vector<Box> solid, holes;
  houseBoxes(p, solid, holes);
  const GridGeometry& g = model.geometry();
  std::size_t wrong = 0, expectedHard = 0;
  for (int z = 0; z < g.dims.z(); ++z)
    for (int y = 0; y < g.dims.y(); ++y)
      for (int x = 0; x < g.dims.x(); ++x) {
        const Eigen::Vector3d c = g.center(Eigen::Vector3i(x, y, z));
        bool in = false;
        for (const Box& b : solid) in = in || b.contains(c);
        for (const Box& b : holes) in = in && !b.contains(c);
        // The first floor's slab has the stair's opening: not stated by the boxes; skip the
        // slab's voxels above the stair.
        const Eigen::Vector3d local = c - Eigen::Vector3d(p.originX, p.originY, 0);
        const bool stairHole = local.z() > p.storeyHeight - p.slabThickness && local.z() < p.storeyHeight &&
                               local.x() > p.stairX - 0.5 && local.x() < p.stairX + p.steps * p.tread + 0.5 &&
                               local.y() > p.stairY - 0.5 && local.y() < p.stairY + p.stairWidth + 0.5;
        if (stairHole) continue;
        expectedHard += in;
        wrong += in != (model.at(x, y, z) == kHard);
      }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(expectedHard, 50000u);
}

TEST_P(BimHouse, BothStoreysAreNavigableAndJoinedByTheStair) {
  test::TempDir dir;
  const IfcHouseParams p;
  std::ofstream(dir.file("house.ifc")) << test::ifcBoxHouse(GetParam(), p);
  const TriangleMesh mesh = io::mergedMesh(readSolid(dir.file("house.ifc")));
  MeshVoxelizer voxelizer;
  voxelizer.setInputMesh(mesh);
  voxelizer.setVoxelSize(0.05);
  voxelizer.setPadding(40);  // 2 m of air: headroom over the upper storey (the house has no roof)
  VoxelModel model;
  voxelizer.compute(model);
  NavigableSpace nav;
  nav.setInputGrid(model);
  NavigableSpaceResult space;
  nav.compute(space);
  double ground = 0, first = 0, stair = 0;
  for (const StoreyArea& s : space.storeys()) {
    if (std::isnan(s.floorZ)) continue;
    if (std::abs(s.floorZ) < 0.01) ground += s.area;
    else if (std::abs(s.floorZ - p.storeyHeight) < 0.01) first += s.area;
  }
  for (const Eigen::Vector3i& v : space.floor()) {
    const double z = floorTop(space.geometry, v);
    stair += z > 0.1 && z < p.storeyHeight - 0.1 ? 0.0025 : 0.0;
  }
  // Inside the walls 5.6 x 3.6 m, less the clearance band along the walls and around the stair.
  EXPECT_GT(ground, 8.0);
  EXPECT_GT(first, 5.0);  // the stair's opening and its guard band are not floor
  EXPECT_GT(stair, 0.5);  // the steps, in the same (largest) component as both storeys
}

const std::string kDuplex = std::string(VOXNAV_SOURCE_DIR) + "/../shared/data/ifc/duplex.ifc";

/// The duplex's entrance doors: on the lowest storey with doors, their centre within 0.6 m of the
/// walls' bounding box in plan (in the outer wall), at floor height.
std::vector<Eigen::Vector3d> entranceDoors(const io::IfcModel& ifc) {
  Eigen::AlignedBox3d walls;
  std::vector<Eigen::AlignedBox3d> doors;
  for (const io::IfcElement& e : ifc.elements) {
    Eigen::AlignedBox3d b;
    for (const Eigen::Vector3f& v : e.mesh.vertices) b.extend(v.cast<double>());
    if (e.baseClass == "IfcWall") walls.extend(b);
    if (e.baseClass == "IfcDoor") doors.push_back(b);
  }
  double lowest = 1e9;
  for (const auto& d : doors) lowest = std::min(lowest, d.min().z());
  std::vector<Eigen::Vector3d> out;
  for (const auto& d : doors) {
    const Eigen::Vector3d c = d.center();
    const double inset = std::min({c.x() - walls.min().x(), walls.max().x() - c.x(), c.y() - walls.min().y(),
                                   walls.max().y() - c.y()});
    if (inset < 0.6 && d.min().z() < lowest + 0.3) out.emplace_back(c.x(), c.y(), d.min().z() + 0.1);
  }
  return out;
}

TEST(BimDuplex, BothStoreysNavigableJoinedByTheStairsAndReachedFromTheEntrances) {
  if (!std::filesystem::exists(kDuplex)) GTEST_SKIP() << kDuplex << " is not here: /work/shared is not mounted";
  io::IfcReadOptions doorOptions;
  doorOptions.mesh = [](const std::string& base, const std::string&) { return base == "IfcDoor" || base == "IfcWall"; };
  const std::vector<Eigen::Vector3d> entrances = entranceDoors(io::readIfc(kDuplex, doorOptions));
  ASSERT_GE(entrances.size(), 2u);  // one per dwelling

  const io::IfcModel ifc = readSolid(kDuplex);
  double level2 = 0.0;
  for (const io::IfcStorey& s : ifc.storeys)
    if (s.name == "Level 2") level2 = s.elevation;
  ASSERT_NEAR(level2, 3.1, 0.01);
  const TriangleMesh mesh = io::mergedMesh(ifc);
  MeshVoxelizer voxelizer;
  voxelizer.setInputMesh(mesh);
  voxelizer.setVoxelSize(0.05);
  voxelizer.setPadding(20);  // 1 m of ground around the house for the entrances
  VoxelModel model;
  voxelizer.compute(model);
  NavigableSpace nav;
  nav.setInputGrid(model);
  nav.keepAllAbove(5.0);  // both dwellings (the largest flat area is the roof)
  NavigableSpaceResult space;
  nav.compute(space);
  // Floor within 0.3 m of each storey's elevation (finish floors sit a little above it), and on
  // the stairs between, all in the one kept component.
  double lower = 0, upper = 0, between = 0;
  const double cell = 0.05 * 0.05;
  for (const Eigen::Vector3i& v : space.floor()) {
    const double z = floorTop(space.geometry, v);
    if (std::abs(z - 0.0) < 0.3) lower += cell;
    else if (std::abs(z - level2) < 0.3) upper += cell;
    else if (z > 0.3 && z < level2 - 0.3) between += cell;
  }
  EXPECT_GT(lower, 40.0);
  EXPECT_GT(upper, 40.0);
  EXPECT_GT(between, 1.0);  // two stairways

  DistanceField field;
  field.setInputSpace(space);
  for (std::size_t i = 0; i < entrances.size(); ++i) field.addExit(entrances[i], "entrance " + std::to_string(i));
  DistanceFieldResult distances;
  field.compute(distances);
  // Every navigable voxel of the upper storey is reached, farther than the stairs are long.
  float upperMax = 0.0f, upperMin = 1e9f;
  std::size_t upperUnreached = 0;
  for (const Eigen::Vector3i& v : space.floor()) {
    if (std::abs(floorTop(space.geometry, v) - level2) >= 0.3) continue;
    const float d = distances.at(v.x(), v.y(), v.z());
    if (!std::isfinite(d)) ++upperUnreached;
    else {
      upperMax = std::max(upperMax, d);
      upperMin = std::min(upperMin, d);
    }
  }
  EXPECT_EQ(upperUnreached, 0u);
  EXPECT_GT(upperMin, 4.0f);  // at least the stair's run and rise
  EXPECT_LT(upperMax, 60.0f);
  // Routes from a random floor voxel of each storey reach an entrance and descend.
  for (const double z : {0.0, level2}) {
    const Eigen::Vector3i* start = nullptr;
    const std::vector<Eigen::Vector3i> floor = space.floor();
    for (const Eigen::Vector3i& v : floor)
      if (std::abs(floorTop(space.geometry, v) - z) < 0.3 && std::isfinite(distances.at(v.x(), v.y(), v.z())) &&
          distances.at(v.x(), v.y(), v.z()) > 5.0f) {
        start = &v;
        break;
      }
    ASSERT_NE(start, nullptr) << "no floor voxel 5 m from the entrances at z " << z;
    const Eigen::Vector3d from = space.geometry.center(*start) + Eigen::Vector3d(0, 0, 0.05);
    const Route route = planRoute(distances, from, 0.5);
    ASSERT_TRUE(route.reached) << "from z " << z;
    EXPECT_GE(route.exit, 0);
    EXPECT_GT(route.voxels.size(), 50u);
  }
}

}  // namespace
}  // namespace voxnav
