// glTF binaries (io/gltf.h): the structure the specification asks for (tests/common/gltf_check.h),
// the y-up frame, sRGB to linear colours, and a round trip through an independent reader (assimp).

#include <gtest/gtest.h>

#include "../common/gltf_check.h"
#include "../common/temp_dir.h"

#include <filesystem>
#include <fstream>
#include <iterator>

#include <Eigen/Geometry>

#include <voxnav/io/gltf.h>
#include <voxnav/io/mesh_import.h>

using namespace voxnav;

namespace {

// One voxel of 0.5 m at (1, 2, 3): its cube, 8 corners, 12 triangles wound outwards.
SceneNode oneVoxelNode() {
  SceneNode n;
  n.name = "voxel";
  n.layer = "model";
  for (int k = 0; k < 8; ++k) {
    n.positions.emplace_back(1.0f + 0.5f * static_cast<float>(k & 1), 2.0f + 0.5f * static_cast<float>((k >> 1) & 1),
                             3.0f + 0.5f * static_cast<float>((k >> 2) & 1));
  }
  n.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return n;
}

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST(Gltf, OneVoxelIsAWellFormedGlbInGltfsYUpFrame) {
  Scene scene;
  scene.nodes.push_back(oneVoxelNode());
  scene.extras.emplace_back("voxel_size_m", 0.5);
  const test::Glb glb = test::checkGlb(io::encodeGlb(scene));
  ASSERT_TRUE(glb.problems.empty()) << glb.problems.front();
  const nlohmann::json& j = glb.json;
  ASSERT_EQ(j["nodes"].size(), 1u);
  EXPECT_EQ(j["nodes"][0]["name"], "voxel");
  EXPECT_EQ(j["nodes"][0]["extras"]["layer"], "model");
  EXPECT_EQ(j["scenes"][0]["extras"]["voxel_size_m"], 0.5);
  const nlohmann::json& prim = j["meshes"][0]["primitives"][0];
  EXPECT_EQ(prim["mode"], 4);
  const nlohmann::json& pos = j["accessors"][prim["attributes"]["POSITION"].get<int>()];
  EXPECT_EQ(pos["count"], 8);
  // World x 1..1.5, y 2..2.5, z 3..3.5 is glTF x 1..1.5, y (= world z) 3..3.5, z (= -world y) -2.5..-2.
  EXPECT_EQ(pos["min"], nlohmann::json({1.0, 3.0, -2.5}));
  EXPECT_EQ(pos["max"], nlohmann::json({1.5, 3.5, -2.0}));
  // 8 vertices: unsigned short indices, 36 of them, 72 bytes.
  const nlohmann::json& idx = j["accessors"][prim["indices"].get<int>()];
  EXPECT_EQ(idx["componentType"], 5123);
  EXPECT_EQ(idx["count"], 36);
  EXPECT_EQ(j["bufferViews"][idx["bufferView"].get<int>()]["byteLength"], 72);
  EXPECT_EQ(j["bufferViews"][pos["bufferView"].get<int>()]["byteLength"], 96);
  // The frame change is a rotation: the cube is still wound outwards (positive volume).
  const std::vector<float> f = glb.floats(prim["attributes"]["POSITION"].get<int>());
  const std::vector<std::uint32_t> t = glb.indices(prim["indices"].get<int>());
  double volume = 0.0;
  for (std::size_t i = 0; i < t.size(); i += 3) {
    auto p = [&](std::uint32_t k) { return Eigen::Vector3d(f[3 * k], f[3 * k + 1], f[3 * k + 2]); };
    volume += p(t[i]).dot(p(t[i + 1]).cross(p(t[i + 2]))) / 6.0;
  }
  EXPECT_NEAR(volume, 0.125, 1e-6);
}

TEST(Gltf, ColoursAreLinearAndModesAndMaterialsAsAsked) {
  Scene scene;
  SceneNode floor = oneVoxelNode();
  floor.colours.assign(8, Rgb{255, 128, 0});
  floor.material.unlit = true;
  scene.nodes.push_back(floor);
  SceneNode line;
  line.name = "route";
  line.mode = SceneMode::Lines;
  line.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  line.indices = {0, 1, 1, 2};
  scene.nodes.push_back(line);
  SceneNode points;
  points.name = "scan";
  points.mode = SceneMode::Points;
  points.positions = {{0, 0, 1}, {0, 0, 2}};
  points.material.opacity = 0.5f;
  scene.nodes.push_back(points);
  scene.nodes.push_back(SceneNode{});  // no positions: left out
  scene.legends.push_back({"floor", "distance to the nearest exit", "m", {{0.0, 1.0, Rgb{1, 2, 3}, ""}}});
  const test::Glb glb = test::checkGlb(io::encodeGlb(scene));
  ASSERT_TRUE(glb.problems.empty()) << glb.problems.front();
  const nlohmann::json& j = glb.json;
  ASSERT_EQ(j["nodes"].size(), 3u);
  EXPECT_EQ(j["meshes"][1]["primitives"][0]["mode"], 1);
  EXPECT_EQ(j["meshes"][2]["primitives"][0]["mode"], 0);
  EXPECT_FALSE(j["meshes"][2]["primitives"][0].contains("indices"));
  EXPECT_EQ(j["materials"][2]["alphaMode"], "BLEND");
  EXPECT_TRUE(j["materials"][0]["extensions"].contains("KHR_materials_unlit"));
  EXPECT_EQ(j["extensionsUsed"], nlohmann::json({"KHR_materials_unlit"}));
  EXPECT_EQ(j["scenes"][0]["extras"]["legends"][0]["bands"][0]["rgb"], nlohmann::json({1, 2, 3}));
  // COLOR_0: normalized unsigned bytes, RGBA, linear: sRGB 128 is linear 0.2158 -> 55.
  const nlohmann::json& col = j["accessors"][j["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"].get<int>()];
  EXPECT_EQ(col["componentType"], 5121);
  EXPECT_TRUE(col["normalized"].get<bool>());
  EXPECT_EQ(col["type"], "VEC4");
  const std::size_t off = j["bufferViews"][col["bufferView"].get<int>()]["byteOffset"].get<std::size_t>();
  EXPECT_EQ(glb.bin[off + 0], 255);
  EXPECT_EQ(glb.bin[off + 1], 55);
  EXPECT_EQ(glb.bin[off + 2], 0);
  EXPECT_EQ(glb.bin[off + 3], 255);
}

TEST(Gltf, ManyVerticesTakeIntIndicesAndBadNodesAreRefused) {
  Scene scene;
  SceneNode big;
  big.name = "big";
  for (int i = 0; i < 70000; ++i) big.positions.emplace_back(static_cast<float>(i), 0.0f, static_cast<float>(i % 3));
  for (std::uint32_t i = 0; i + 2 < 70000; i += 3) big.indices.insert(big.indices.end(), {i, i + 1, i + 2});
  scene.nodes.push_back(big);
  const test::Glb glb = test::checkGlb(io::encodeGlb(scene));
  ASSERT_TRUE(glb.problems.empty()) << glb.problems.front();
  EXPECT_EQ(glb.json["accessors"][glb.json["meshes"][0]["primitives"][0]["indices"].get<int>()]["componentType"], 5125);

  Scene bad;
  bad.nodes.push_back(oneVoxelNode());
  bad.nodes[0].indices.push_back(8);  // past the vertices (and not a multiple of 3)
  EXPECT_THROW((void)io::encodeGlb(bad), std::invalid_argument);
  bad.nodes[0] = oneVoxelNode();
  bad.nodes[0].colours.resize(3);
  EXPECT_THROW((void)io::encodeGlb(bad), std::invalid_argument);
  bad.nodes[0] = oneVoxelNode();
  bad.nodes[0].positions[0].x() = std::numeric_limits<float>::infinity();
  EXPECT_THROW((void)io::encodeGlb(bad), std::invalid_argument);
}

TEST(Gltf, AssimpReadsTheFileBackInVoxnavsFrame) {
  // The independent reader: assimp's glTF 2 importer, through io::readMesh (which turns y-up
  // files to z-up). The cube comes back where it was, with its volume.
  test::TempDir dir;
  Scene scene;
  scene.nodes.push_back(oneVoxelNode());
  io::writeGlb(dir.file("voxel.glb"), scene);
  EXPECT_EQ(dir.entries(), 1u);  // no temporary left behind
  EXPECT_TRUE(test::checkGlb(readBytes(dir.file("voxel.glb"))).problems.empty());
  const TriangleMesh mesh = io::readMesh(dir.file("voxel.glb"));
  ASSERT_EQ(mesh.triangles.size(), 12u);
  Eigen::Vector3f lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const Eigen::Vector3f& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3f(1.0f, 2.0f, 3.0f), 1e-6f)) << lo.transpose();
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3f(1.5f, 2.5f, 3.5f), 1e-6f)) << hi.transpose();
  double volume = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    volume += mesh.vertices[t.x()].cast<double>().dot(mesh.vertices[t.y()].cast<double>().cross(mesh.vertices[t.z()].cast<double>())) / 6.0;
  }
  EXPECT_NEAR(volume, 0.125, 1e-6);
}
