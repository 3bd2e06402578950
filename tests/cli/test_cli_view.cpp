// `voxnav export` and `voxnav view` end to end: the scene of a navigation, its layers and legend,
// the page's files, and the refusals (tests/browser opens the page in Chromium).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "../common/gltf_check.h"
#include "../common/temp_dir.h"
#include "cli_runner.h"
#include "cli_worlds.h"

using voxnav::test::runCli;
using voxnav::test::TempDir;

namespace {

std::vector<std::uint8_t> fileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

/// The two rooms built and navigated to the west exit from the east room, in dir/nav; returns
/// navigate's JSON summary.
nlohmann::json navigatedRooms(const TempDir& dir) {
  std::ofstream(dir.file("rooms.boxes")) << voxnav::test::kTwoRooms;
  EXPECT_EQ(runCli("-q build boxes " + dir.file("rooms.boxes") + " -o " + dir.file("rooms.nrrd")).exitCode, 0);
  const auto r = runCli("--json navigate " + dir.file("rooms.nrrd") + " --exit 0.5,1.6,0.1 --exit-name west --from 5.5,0.4,0.1 -o " +
                        dir.file("nav"), true);
  EXPECT_EQ(r.exitCode, 0) << r.output;
  return nlohmann::json::parse(r.output);
}

std::map<std::string, int> layersOf(const nlohmann::json& gltf) {
  std::map<std::string, int> n;
  for (const auto& node : gltf["nodes"]) ++n[node["extras"]["layer"].get<std::string>()];
  return n;
}

}  // namespace

TEST(CliExport, ANavigationIsAWellFormedSceneWithItsLayersLegendAndFloor) {
  TempDir dir;
  const nlohmann::json nav = navigatedRooms(dir);
  const auto r = runCli("--json export " + dir.file("nav") + " -o " + dir.file("rooms.glb"), true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["outputs"][0]["kind"], "scene");
  const voxnav::test::Glb glb = voxnav::test::checkGlb(fileBytes(dir.file("rooms.glb")));
  ASSERT_TRUE(glb.problems.empty()) << glb.problems.front();
  EXPECT_EQ(j["glb_bytes"], std::filesystem::file_size(dir.file("rooms.glb")));
  EXPECT_EQ(layersOf(glb.json), (std::map<std::string, int>{{"model", 1}, {"floor", 1}, {"floor-exits", 1}, {"routes", 1}, {"exits", 1}}));
  // The merged surface of a slab and a wall with a door: a few dozen triangles, not 2 per face.
  EXPECT_LT(j["model_triangles"].get<int>(), 100);
  EXPECT_GT(j["model_triangles"].get<int>(), 12);
  for (const auto& node : glb.json["nodes"]) {
    if (node["extras"]["layer"] != "floor") continue;
    EXPECT_EQ(node["extras"]["voxels"], nav["navigable_floor_voxels"]);
    // The floor's top faces at the slab's top (z 0.1 m: glTF y), lifted by a twentieth of a voxel.
    const auto& mesh = glb.json["meshes"][node["mesh"].get<int>()]["primitives"][0];
    const auto& pos = glb.json["accessors"][mesh["attributes"]["POSITION"].get<int>()];
    EXPECT_NEAR(pos["min"][1].get<double>(), 0.1025, 1e-5);
    EXPECT_NEAR(pos["max"][1].get<double>(), 0.1025, 1e-5);
    EXPECT_TRUE(mesh["attributes"].contains("COLOR_0"));
    // glTF multiplies COLOR_0 by the base colour: white, so the floor shows the legend's colours.
    EXPECT_EQ(glb.json["materials"][mesh["material"].get<int>()]["pbrMetallicRoughness"]["baseColorFactor"], nlohmann::json({1.0, 1.0, 1.0, 1.0}));
  }
  // The legend spans 0 to the farthest floor voxel's distance, in 20 bands.
  const auto& legends = glb.json["scenes"][0]["extras"]["legends"];
  ASSERT_EQ(legends.size(), 2u);
  EXPECT_EQ(legends[0]["layer"], "floor");
  ASSERT_EQ(legends[0]["bands"].size(), 20u);
  EXPECT_EQ(legends[0]["bands"][0]["from"], 0.0);
  EXPECT_LE(legends[0]["bands"][19]["to"].get<double>(), nav["max_distance_m"].get<double>() + 1e-6);
  EXPECT_GT(legends[0]["bands"][19]["to"].get<double>(), 5.0);
  EXPECT_EQ(legends[1]["bands"][0]["label"], "west");
  EXPECT_EQ(glb.json["scenes"][0]["extras"]["voxel_size_m"], 0.05);
}

TEST(CliExport, AModelAloneAndWhatIsRefused) {
  TempDir dir;
  navigatedRooms(dir);
  ASSERT_EQ(runCli("-q export " + dir.file("rooms.nrrd") + " -o " + dir.file("model.glb")).exitCode, 0);
  const voxnav::test::Glb glb = voxnav::test::checkGlb(fileBytes(dir.file("model.glb")));
  ASSERT_TRUE(glb.problems.empty()) << glb.problems.front();
  EXPECT_EQ(layersOf(glb.json), (std::map<std::string, int>{{"model", 1}}));
  // The model box: 6.2 x 3.2 x 2.6 m, in glTF's frame x, z up (y), -y.
  const auto& pos = glb.json["accessors"][0];
  EXPECT_NEAR(pos["max"][0].get<double>(), 6.2, 1e-5);
  EXPECT_NEAR(pos["max"][1].get<double>(), 2.6, 1e-5);
  EXPECT_NEAR(pos["min"][2].get<double>(), -3.2, 1e-5);

  // A folder that is not a navigation; a manifest whose model moved (then --model); stations marked.
  std::filesystem::create_directories(dir.file("empty"));
  auto r = runCli("export " + dir.file("empty") + " -o " + dir.file("x.glb"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("holds no navigation.json"), std::string::npos) << r.output;
  std::filesystem::rename(dir.file("rooms.nrrd"), dir.file("moved.nrrd"));
  r = runCli("export " + dir.file("nav") + " -o " + dir.file("x.glb"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("--model"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.glb")));
  std::ofstream(dir.file("stations.csv")) << "name,x,y,z\ns1,1.5,1.6,1.6\ns2,4.5,1.6,1.6\n";
  r = runCli("-q export " + dir.file("nav/navigation.json") + " --model " + dir.file("moved.nrrd") + " --stations " +
             dir.file("stations.csv") + " -o " + dir.file("x.glb"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(layersOf(voxnav::test::checkGlb(fileBytes(dir.file("x.glb"))).json)["stations"], 2);
  // A navigation of another grid is refused naming the file.
  std::ofstream(dir.file("small.boxes")) << "grid(size = (2, 2, 2), voxel = 10cm)\nadd box((0, 0, 0), (2, 2, 0.1))\n";
  ASSERT_EQ(runCli("-q build boxes " + dir.file("small.boxes") + " -o " + dir.file("small.nrrd")).exitCode, 0);
  r = runCli("export " + dir.file("nav") + " --model " + dir.file("small.nrrd") + " -o " + dir.file("y.glb"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("navigable.nrrd"), std::string::npos) << r.output;
}

TEST(CliView, WritesASelfContainedPageAndNeedsThreeJs) {
  TempDir dir;
  navigatedRooms(dir);
  const auto r = runCli("--json view " + dir.file("nav") + " -o " + dir.file("page"), true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::filesystem::path page = dir.path() / "page";
  // Every script the page loads is beside it (nothing is fetched from elsewhere).
  std::ifstream html(page / "index.html");
  const std::string text((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  for (const char* script : {"three.min.js", "GLTFLoader.js", "OrbitControls.js", "scene-data.js", "voxnav-view.js"}) {
    EXPECT_NE(text.find(std::string("<script src=\"") + script + "\">"), std::string::npos) << script;
    EXPECT_GT(std::filesystem::file_size(page / script), 1000u) << script;
  }
  EXPECT_EQ(text.find("type=\"module\""), std::string::npos);  // module scripts do not load from file://
  EXPECT_EQ(text.find("http"), std::string::npos);
  // scene-data.js carries the .glb as base64 (4 characters per 3 bytes) and the navigation data.
  std::ifstream data(page / "scene-data.js");
  const std::string js((std::istreambuf_iterator<char>(data)), std::istreambuf_iterator<char>());
  const std::string prefix = "window.VOXNAV_DATA = ";
  const std::size_t at = js.find(prefix);
  ASSERT_NE(at, std::string::npos);
  const nlohmann::json d = nlohmann::json::parse(js.substr(at + prefix.size(), js.rfind(';') - at - prefix.size()));
  EXPECT_EQ(d["glb"].get<std::string>().size(), (std::filesystem::file_size(page / "scene.glb") + 2) / 3 * 4);
  EXPECT_EQ(d["nav"]["metric"], "chamfer");
  EXPECT_EQ(d["nav"]["moves"].size(), 26u);
  EXPECT_EQ(d["nav"]["exits"], nlohmann::json({"west"}));

  // Without three.js: exit 3 naming the package.
  setenv("VOXNAV_THREE_DIR", dir.file("no-three").c_str(), 1);
  const auto bad = runCli("view " + dir.file("nav") + " -o " + dir.file("page2"));
  unsetenv("VOXNAV_THREE_DIR");
  EXPECT_EQ(bad.exitCode, 3) << bad.output;
  EXPECT_NE(bad.output.find("libjs-three"), std::string::npos) << bad.output;
}

TEST(CliExport, TheApartmentsSceneIsWellUnderFiveMegabytes) {
  TempDir dir;
  const std::string boxes = std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/apartment.boxes";
  ASSERT_EQ(runCli("-q build boxes " + boxes + " -o " + dir.file("apt.nrrd")).exitCode, 0);
  ASSERT_EQ(runCli("-q navigate " + dir.file("apt.nrrd") + " --exit 10.125,5.125,0.10 --random-sources 10 --no-pictures -o " +
                   dir.file("nav")).exitCode, 0);
  const auto r = runCli("--json export " + dir.file("nav") + " -o " + dir.file("apt.glb"), true);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  const voxnav::test::Glb glb = voxnav::test::checkGlb(fileBytes(dir.file("apt.glb")));
  ASSERT_TRUE(glb.problems.empty()) << glb.problems.front();
  EXPECT_LT(std::filesystem::file_size(dir.file("apt.glb")), 5u << 20);
  // Merged faces: the 1.0 M hard voxels' surface in thousands of triangles (about 950 k unmerged faces).
  EXPECT_LT(j["model_triangles"].get<int>(), 50000);
  EXPECT_EQ(layersOf(glb.json)["routes"], 10);
}
