// `voxnav --json`: every command's summary checked against docs/voxnav-summary.schema.json (with
// tests/common/json_schema.h, itself tested here on documents that must fail), its inputs and
// outputs existing on disk, and the failure object of exit codes 2, 3 and 4.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../common/ifc_house.h"
#include "../common/json_schema.h"
#include "../common/pgm.h"
#include "../common/temp_dir.h"
#include "../common/text_files.h"
#include "cli_runner.h"

using voxnav::test::JsonSchema;
using voxnav::test::runCli;
using voxnav::test::TempDir;

namespace {

const JsonSchema& summarySchema() { return voxnav::test::voxnavSummarySchema(); }

/// `voxnav --json ARGS`: the exit code expected, stdout one JSON document that the schema
/// accepts, with that exit code and command; every input and output file exists.
nlohmann::json runJson(const std::string& args, int exitCode, const std::string& command) {
  const voxnav::test::CliRun r = runCli("--json " + args, /*stdoutOnly=*/true);
  EXPECT_EQ(r.exitCode, exitCode) << args << "\n" << r.output;
  nlohmann::json j = nlohmann::json::parse(r.output, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    ADD_FAILURE() << "not one JSON document on stdout: " << args << "\n" << r.output;
    return nlohmann::json::object();
  }
  EXPECT_EQ(summarySchema().explain(j), "") << args;
  EXPECT_EQ(j.value("exit_code", -1), exitCode);
  EXPECT_EQ(j.value("command", nlohmann::json()), command.empty() ? nlohmann::json() : nlohmann::json(command));
  for (const char* list : {"inputs", "outputs"}) {
    for (const auto& f : j.value(list, nlohmann::json::array())) {
      EXPECT_TRUE(std::filesystem::exists(f["path"].get<std::string>())) << list << ": " << f;
    }
  }
  return j;
}

/// The paths of `j[list]` of kind `kind`.
std::vector<std::string> listed(const nlohmann::json& j, const char* list, const std::string& kind) {
  std::vector<std::string> out;
  for (const auto& f : j[list]) {
    if (f["kind"] == kind) out.push_back(f["path"].get<std::string>());
  }
  return out;
}

// Arms of 8 x 2 m at 10 cm, walls 0.2 m thick, open at the top (as in test_cli_plan.cpp).
const char* kJsonLRoomScript =
    "grid(size = (9, 9, 3), voxel = 10cm)\n"
    "add box((0.3, 0.3, 0), (8.7, 2.7, 2.8))\n"
    "add box((0.3, 0.3, 0), (2.7, 8.7, 2.8))\n"
    "sub box((0.5, 0.5, 0.1), (8.5, 2.5, 2.8))\n"
    "sub box((0.5, 0.5, 0.1), (2.5, 8.5, 2.8))\n";

/// The L room built (l.nrrd) and two stations in it (stations.csv).
struct LRoom {
  TempDir dir;
  std::string model, stations;
  LRoom() {
    voxnav::test::writeText(dir.file("l.boxes"), kJsonLRoomScript);
    model = dir.file("l.nrrd");
    stations = dir.file("stations.csv");
    voxnav::test::writeText(stations, "name,x,y,z\na,1.5,1.5,1.5\nb,6.5,1.5,1.5\n");
    EXPECT_EQ(runCli("-q build boxes " + dir.file("l.boxes") + " -o " + model).exitCode, 0);
  }
};

const nlohmann::json kLGrid = {{"dims", {90, 90, 30}}, {"voxel_size_m", 0.1}, {"origin_m", {0.0, 0.0, 0.0}}};

}  // namespace

// ------------------------------------------------------------------------------------------------
// The validator: each supported keyword rejects what it should, so a passing summary means something.

TEST(JsonSchema, RejectsWrongTypesMissingAndExtraKeysAndValuesOutsideEnums) {
  const JsonSchema s(nlohmann::json::parse(R"({
    "type": "object", "required": ["n", "kind"], "additionalProperties": false,
    "properties": {
      "n": {"type": "integer", "minimum": 0},
      "kind": {"enum": ["a", "b"]},
      "xyz": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3},
      "z": {"type": ["number", "null"]},
      "v": {"const": 1},
      "m": {"type": "object", "additionalProperties": {"type": "number"}},
      "r": {"$ref": "#/$defs/named"},
      "o": {"oneOf": [{"type": "string"}, {"$ref": "#/$defs/named"}]}
    },
    "$defs": {"named": {"type": "object", "required": ["name"], "properties": {"name": {"type": "string"}},
                        "additionalProperties": false}}
  })"));
  const auto ok = nlohmann::json::parse(R"({"n": 3, "kind": "a", "xyz": [1, 2.5, 3], "z": null, "v": 1,
                                            "m": {"x": 1.5}, "r": {"name": "q"}, "o": "s"})");
  EXPECT_EQ(s.explain(ok), "");
  auto expectError = [&](const char* doc, const std::string& fragment) {
    const std::string e = s.explain(nlohmann::json::parse(doc));
    EXPECT_NE(e.find(fragment), std::string::npos) << doc << " gave: " << e;
  };
  expectError(R"({"kind": "a"})", "the key \"n\" is missing");
  expectError(R"({"n": 1.5, "kind": "a"})", "/n: expected type \"integer\"");
  expectError(R"({"n": -1, "kind": "a"})", "/n: -1 is below the minimum 0");
  expectError(R"({"n": 1, "kind": "c"})", "/kind: \"c\" is not one of");
  expectError(R"({"n": 1, "kind": "a", "extra": 0})", "/extra: the key is not in the schema");
  expectError(R"({"n": 1, "kind": "a", "xyz": [1, 2]})", "/xyz: fewer than 3 items");
  expectError(R"({"n": 1, "kind": "a", "xyz": [1, 2, "3"]})", "/xyz/2: expected type \"number\"");
  expectError(R"({"n": 1, "kind": "a", "z": "high"})", "/z: expected type [\"number\",\"null\"]");
  expectError(R"({"n": 1, "kind": "a", "v": 2})", "/v: expected 1");
  expectError(R"({"n": 1, "kind": "a", "m": {"x": "1"}})", "/m/x: expected type \"number\"");
  expectError(R"({"n": 1, "kind": "a", "r": {"name": 1}})", "/r/name: expected type \"string\"");
  expectError(R"({"n": 1, "kind": "a", "o": 5})", "/o: matches 0 of the oneOf branches");
  // A keyword the validator does not implement is refused rather than skipped.
  EXPECT_THROW((void)JsonSchema(nlohmann::json::parse(R"({"pattern": "a*"})")).validate("a"), std::invalid_argument);
}

TEST(JsonSchema, TheSummarySchemaRefusesTheOldKeys) {
  // A build summary of schema version 1, then the same with what the summaries used to say.
  const nlohmann::json good = nlohmann::json::parse(R"({
    "schema_version": 1, "command": "build boxes", "exit_code": 0, "peak_memory_bytes": 1000,
    "inputs": [{"path": "a.boxes", "kind": "box_script"}], "outputs": [{"path": "a.nrrd", "kind": "model"}],
    "grid": {"dims": [2, 2, 2], "voxel_size_m": 0.1, "origin_m": [0, 0, 0]},
    "voxels": 8, "hard_voxels": 4, "boxes": 1, "clipped_boxes": 0,
    "seconds": {"build": 0.1, "write": 0.1, "total": 0.2}})");
  EXPECT_EQ(summarySchema().explain(good), "");
  auto bad = good;
  bad["dims"] = {2, 2, 2};
  EXPECT_NE(summarySchema().explain(bad), "");
  bad = good;
  bad["grid"] = "2 x 2 x 2 voxels of 0.1 m";
  EXPECT_NE(summarySchema().explain(bad), "");
  bad = good;
  bad["seconds"] = 0.2;
  EXPECT_NE(summarySchema().explain(bad), "");
  bad = good;
  bad["outputs"][0]["kind"] = "nrrd";
  EXPECT_NE(summarySchema().explain(bad), "");
  bad = good;
  bad.erase("exit_code");
  EXPECT_NE(summarySchema().explain(bad), "");
  bad = good;
  bad["command"] = "build";
  EXPECT_NE(summarySchema().explain(bad), "");
}

// ------------------------------------------------------------------------------------------------
// Every command.

TEST(CliJson, BuildBoxesFloorplanAndMesh) {
  TempDir dir;
  voxnav::test::writeText(dir.file("inc.boxes"), "add box((0, 0, 0), (2, 2, 0.1))\n");
  voxnav::test::writeText(dir.file("room.boxes"), "grid(size = (2, 2, 1), voxel = 0.1)\ninclude \"inc.boxes\"\n");
  auto j = runJson("build boxes " + dir.file("room.boxes") + " -o " + dir.file("room.nrrd"), 0, "build boxes");
  EXPECT_EQ(j["grid"], nlohmann::json({{"dims", {20, 20, 10}}, {"voxel_size_m", 0.1}, {"origin_m", {0.0, 0.0, 0.0}}}));
  EXPECT_EQ(listed(j, "inputs", "box_script"), std::vector<std::string>({dir.file("room.boxes"), dir.file("inc.boxes")}));
  EXPECT_EQ(listed(j, "outputs", "model"), std::vector<std::string>({dir.file("room.nrrd")}));
  EXPECT_EQ(j["hard_voxels"], 400);

  // A floor plan: one storey of 4 x 3 m at 20 px/m on a slab at 0.2 m.
  voxnav::test::writePgm(dir.file("slab.pgm"), 80, 60, [](int, int) { return 0; });
  voxnav::test::writePgm(dir.file("walls.pgm"), 80, 60, [](int c, int r) { return c < 4 || c >= 76 || r < 4 || r >= 56 ? 0 : 255; });
  voxnav::test::writeText(dir.file("plan.json"), R"({"scale": {"pixels_per_metre": 20},
    "slabs": [{"image": "slab.pgm", "elevation": 0.2, "thickness": 0.2}],
    "storeys": [{"walls": "walls.pgm", "slab": 0, "height": 2.5}]})");
  j = runJson("build floorplan " + dir.file("plan.json") + " -o " + dir.file("fp.nrrd") + " --surface " + dir.file("fp.ply"), 0,
              "build floorplan");
  EXPECT_EQ(j["grid"]["dims"], nlohmann::json({80, 60, 54}));
  ASSERT_EQ(j["storeys"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["storeys"][0]["floor_z_m"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(j["storeys"][0]["height_m"].get<double>(), 2.5);
  EXPECT_EQ(listed(j, "inputs", "image").size(), 2u);
  EXPECT_EQ(listed(j, "outputs", "surface_mesh"), std::vector<std::string>({dir.file("fp.ply")}));

  // A closed 2 m cube as OBJ, and the IFC house.
  voxnav::test::writeText(dir.file("cube.obj"),
                          "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nv 0 0 2\nv 2 0 2\nv 2 2 2\nv 0 2 2\n"
                          "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  j = runJson("build mesh " + dir.file("cube.obj") + " --voxel-size 0.1 -o " + dir.file("cube.nrrd"), 0, "build mesh");
  EXPECT_EQ(j["grid"]["dims"], nlohmann::json({22, 22, 22}));  // 20 voxels and one of padding each side
  EXPECT_EQ(j["hard_voxels"], 20 * 20 * 20);
  EXPECT_EQ(listed(j, "inputs", "mesh"), std::vector<std::string>({dir.file("cube.obj")}));
  voxnav::test::writeText(dir.file("house.ifc"), voxnav::test::ifcBoxHouse(voxnav::test::IfcSchema::Ifc4, {}));
  j = runJson("build mesh " + dir.file("house.ifc") + " -o " + dir.file("house.nrrd"), 0, "build mesh");
  EXPECT_EQ(j["ifc_schema"], "IFC4");
  ASSERT_EQ(j["storeys"].size(), 2u);
  EXPECT_NEAR(j["storeys"][1]["floor_z_m"].get<double>(), 3.0, 1e-9);
  EXPECT_EQ(listed(j, "inputs", "ifc").size(), 1u);
}

TEST(CliJson, InfoOfAModelAScanAndAnIfcFile) {
  LRoom l;
  auto j = runJson("info " + l.model, 0, "info");
  EXPECT_EQ(j["grid"], kLGrid);
  EXPECT_EQ(j["format"], "NRRD");
  EXPECT_EQ(listed(j, "inputs", "model"), std::vector<std::string>({l.model}));
  ASSERT_EQ(runCli("-q simulate " + l.model + " --stations " + l.stations + " --scanner demo --h-res 4 --v-res 4 --no-pictures -o " +
                   l.dir.file("scans"))
                .exitCode,
            0);
  j = runJson("info " + l.dir.file("scans/a.pcd"), 0, "info");
  ASSERT_EQ(j["scans"].size(), 1u);
  EXPECT_EQ(j["scans"][0]["position_m"], nlohmann::json({1.5, 1.5, 1.5}));
  EXPECT_EQ(listed(j, "inputs", "scan").size(), 1u);
  voxnav::test::writeText(l.dir.file("house.ifc"), voxnav::test::ifcBoxHouse(voxnav::test::IfcSchema::Ifc2x3, {}));
  j = runJson("info " + l.dir.file("house.ifc"), 0, "info");
  EXPECT_EQ(j["ifc_schema"], "IFC2X3");
  EXPECT_EQ(j["storeys"].size(), 2u);
}

TEST(CliJson, RenderAndNavigate) {
  LRoom l;
  auto j = runJson("render " + l.model + " --width 320 -o " + l.dir.file("l.png"), 0, "render");
  EXPECT_EQ(j["width_px"], 320);
  EXPECT_EQ(j["grid"], kLGrid);
  EXPECT_EQ(listed(j, "outputs", "picture"), std::vector<std::string>({l.dir.file("l.png")}));
  j = runJson("navigate " + l.model + " --exit 1.5,8,0.1 --from 8,1.5,0.1 -o " + l.dir.file("nav"), 0, "navigate");
  EXPECT_EQ(j["grid"], kLGrid);
  ASSERT_EQ(j["storeys"].size(), 1u);
  EXPECT_NEAR(j["storeys"][0]["floor_z_m"].get<double>(), 0.1, 1e-9);
  ASSERT_EQ(j["routes"].size(), 1u);
  EXPECT_TRUE(j["routes"][0]["reached"].get<bool>());
  EXPECT_EQ(j["routes"][0]["from_m"], nlohmann::json({8.0, 1.5, 0.1}));
  EXPECT_EQ(listed(j, "outputs", "field"), std::vector<std::string>({l.dir.file("nav/distance.nrrd")}));
  EXPECT_EQ(listed(j, "outputs", "routes").size(), 2u);  // GeoJSON and CSV
  EXPECT_FALSE(listed(j, "outputs", "picture").empty());
  for (const char* step : {"read", "navigable_space", "distance_field", "routes", "write", "render", "total"}) {
    EXPECT_TRUE(j["seconds"].contains(step)) << step;
  }
}

TEST(CliJson, ExportAndView) {
  LRoom l;
  ASSERT_EQ(runCli("-q navigate " + l.model + " --exit 1.5,8,0.1 --from 8,1.5,0.1 --no-pictures -o " + l.dir.file("nav")).exitCode, 0);
  auto j = runJson("export " + l.dir.file("nav") + " --stations " + l.stations + " -o " + l.dir.file("l.glb"), 0, "export");
  EXPECT_EQ(j["grid"], kLGrid);
  EXPECT_EQ(listed(j, "outputs", "scene"), std::vector<std::string>({l.dir.file("l.glb")}));
  EXPECT_EQ(listed(j, "inputs", "navigation_result"), std::vector<std::string>({l.dir.file("nav/navigation.json")}));
  EXPECT_EQ(listed(j, "inputs", "model"), std::vector<std::string>({l.model}));
  EXPECT_EQ(j["layers"]["stations"], 2);
  j = runJson("view " + l.model + " -o " + l.dir.file("page"), 0, "view");
  EXPECT_EQ(listed(j, "outputs", "page"), std::vector<std::string>({l.dir.file("page/index.html")}));
  EXPECT_EQ(j["layers"], nlohmann::json({{"model", 1}}));
  for (const char* step : {"read", "write", "total"}) EXPECT_TRUE(j["seconds"].contains(step)) << step;
}

TEST(CliJson, SimulateCarveAndRegister) {
  LRoom l;
  auto j = runJson("simulate " + l.model + " --stations " + l.stations + " --scanner demo --h-res 4 --v-res 4 -o " +
                       l.dir.file("scans"),
                   0, "simulate");
  EXPECT_EQ(j["grid"], kLGrid);
  ASSERT_EQ(j["stations"].size(), 2u);
  EXPECT_EQ(j["returns"], j["stations"][0]["returns"].get<std::size_t>() + j["stations"][1]["returns"].get<std::size_t>());
  EXPECT_EQ(listed(j, "outputs", "scan"), std::vector<std::string>({l.dir.file("scans/a.pcd"), l.dir.file("scans/b.pcd")}));
  EXPECT_EQ(listed(j, "inputs", "stations"), std::vector<std::string>({l.stations}));

  const std::string scans = l.dir.file("scans/a.pcd") + " " + l.dir.file("scans/b.pcd");
  j = runJson("carve " + scans + " --truth " + l.model + " -o " + l.dir.file("carved.nrrd"), 0, "carve");
  EXPECT_EQ(j["grid"], kLGrid);  // the truth's
  EXPECT_EQ(j["scan_count"], 2);
  ASSERT_EQ(j["scans"].size(), 2u);
  EXPECT_EQ(j["scans"][1]["position_m"], nlohmann::json({6.5, 1.5, 1.5}));
  EXPECT_EQ(listed(j, "inputs", "scan").size(), 2u);
  EXPECT_EQ(listed(j, "outputs", "carved_model"), std::vector<std::string>({l.dir.file("carved.nrrd")}));
  EXPECT_EQ(listed(j, "outputs", "picture").size(), 3u);
  for (const char* step : {"read", "carve", "evidence", "write", "evaluate", "pictures", "total"}) {
    EXPECT_TRUE(j["seconds"].contains(step)) << step;
  }

  // Simulated scans are exact: registration converges, or says why not (exit 5) in the same layout.
  const voxnav::test::CliRun r = runCli("-q register " + scans + " -o " + l.dir.file("probe"));
  j = runJson("register " + scans + " -o " + l.dir.file("reg"), r.exitCode == 5 ? 5 : 0, "register");
  ASSERT_EQ(j["scans"].size(), 2u);
  EXPECT_EQ(listed(j, "outputs", "poses"), std::vector<std::string>({l.dir.file("reg/poses.csv")}));
  EXPECT_EQ(listed(j, "outputs", "data"), std::vector<std::string>({l.dir.file("reg/registration.json")}));
  EXPECT_EQ(listed(j, "outputs", "scan").size(), 2u);
}

TEST(CliJson, PlanAndStudy) {
  LRoom l;
  const std::string scanner = " --scanner demo --h-res 1 --v-res 1 --elevation-min -90 --max-range 5 --floor-spacing 1";
  auto j = runJson("plan " + l.model + scanner + " -o " + l.dir.file("plan"), 0, "plan");
  EXPECT_EQ(j["grid"], kLGrid);
  EXPECT_EQ(j["stations"].size(), 2u);
  EXPECT_EQ(listed(j, "outputs", "stations"), std::vector<std::string>({l.dir.file("plan/stations.csv")}));
  for (const char* step : {"candidates", "visibility", "selection", "verification", "total"}) {
    EXPECT_TRUE(j["seconds"].contains(step)) << step;
  }
  j = runJson("study " + l.model + " --exit 1.5,1.5,0.1 --stations " + l.stations +
                  " --scanners -60 --step 2 --random-draws 1 --sources 5 -o " + l.dir.file("study"),
              0, "study");
  ASSERT_EQ(j["scanners"].size(), 1u);
  EXPECT_EQ(listed(j, "outputs", "report"), std::vector<std::string>({l.dir.file("study/study.md")}));
  EXPECT_EQ(listed(j, "outputs", "picture"), std::vector<std::string>({l.dir.file("study/study_iou_60.png")}));
}

TEST(CliJson, FloorplanWallsAndMlstruct) {
  TempDir dir;
  // A 4 x 3 m room with walls 0.2 m thick at 50 px/m, 1 m of paper around it.
  auto wall = [](int c, int r) {
    const bool box = c >= 50 && c < 250 && r >= 50 && r < 200, inner = c >= 60 && c < 240 && r >= 60 && r < 190;
    return box && !inner ? 0 : 255;
  };
  voxnav::test::writePgm(dir.file("d.pgm"), 300, 250, wall);
  auto j = runJson("floorplan walls " + dir.file("d.pgm") + " --pixels-per-metre 50 --force -o " + dir.file("w.png"), 0,
                   "floorplan walls");
  EXPECT_EQ(j["size_px"], nlohmann::json({300, 250}));
  EXPECT_EQ(listed(j, "outputs", "image"), std::vector<std::string>({dir.file("w.png")}));
  EXPECT_TRUE(j["seconds"].contains("ink"));

  // The same drawing as floor 1 of an MLStructFP plan: its four walls as rectangles, y down.
  nlohmann::json rects = nlohmann::json::object();
  const double s = 50.0;
  const int boxes[4][4] = {{50, 50, 250, 60}, {50, 190, 250, 200}, {50, 50, 60, 200}, {240, 50, 250, 200}};
  for (int k = 0; k < 4; ++k) {
    const auto& b = boxes[k];
    rects[std::to_string(k + 1)] = {{"floorID", 1},
                                    {"x", {b[0] / s, b[2] / s, b[2] / s, b[0] / s}},
                                    {"y", {-b[1] / s, -b[1] / s, -b[3] / s, -b[3] / s}}};
  }
  const nlohmann::json fp = {{"floor", {{"1", {{"image", "d.pgm"}, {"scale", s}}}}},
                             {"rect", rects},
                             {"slab", {{"9", {{"floorID", 1}, {"x", {1.0, 5.0, 5.0, 1.0}}, {"y", {-1.0, -1.0, -4.0, -4.0}}}}}}};
  voxnav::test::writeText(dir.file("fp.json"), fp.dump());
  j = runJson("floorplan mlstruct " + dir.file("fp.json") + " --force --stack -o " + dir.file("ml"), 0, "floorplan mlstruct");
  ASSERT_EQ(j["floors"].size(), 1u);
  EXPECT_EQ(j["floors"][0]["floor"], "1");
  EXPECT_GT(j["floors"][0]["score"]["iou"].get<double>(), 0.9);
  EXPECT_EQ(listed(j, "outputs", "floorplan_config").size(), 2u);  // the floor's and the stack's
  EXPECT_EQ(listed(j, "inputs", "mlstruct_plan"), std::vector<std::string>({dir.file("fp.json")}));
}

TEST(CliJson, DemoOfTheOffice) {
  // The apartment's demo (over a minute) is checked against the schema where test_cli.cpp runs it
  // (Cli.DemoWritesTheSectionThreeAndFourResults and the carving test); here the office at 18 cm.
  TempDir dir;
  const auto j = runJson("demo --dataset office --downscale 12 -o " + dir.file("office"), 0, "demo");
  EXPECT_EQ(j["dataset"], "office");
  EXPECT_NEAR(j["grid"]["voxel_size_m"].get<double>(), 12 * 0.01524, 1e-9);
  EXPECT_EQ(j["navigation"]["paper"]["grid"], j["grid"]);
  EXPECT_EQ(j["navigation"]["pedestrian"]["grid"], j["grid"]);
  EXPECT_EQ(listed(j, "outputs", "floorplan_config"), std::vector<std::string>({dir.file("office/plans/office.json")}));
  EXPECT_EQ(listed(j, "outputs", "report"), std::vector<std::string>({dir.file("office/report.md")}));
  EXPECT_EQ(listed(j, "outputs", "field").size(), 2u);  // paper_ and pedestrian_distance.nrrd
  for (const char* step : {"draw_plans", "build", "write_model", "paper", "pedestrian", "render", "total"}) {
    EXPECT_TRUE(j["seconds"].contains(step)) << step;
  }
}

// ------------------------------------------------------------------------------------------------
// Failures: the object on stdout, with the exit code, the message and (bad input) the file.

TEST(CliJson, FailuresPrintTheFailureObject) {
  TempDir dir;
  // 2: a command line CLI11 refuses (no -o), an option value the command refuses, no command.
  voxnav::test::writeText(dir.file("room.boxes"), "grid(size = (2, 2, 1), voxel = 0.1)\nadd box((0, 0, 0), (2, 2, 0.1))\n");
  auto j = runJson("build boxes " + dir.file("room.boxes"), 2, "build boxes");
  EXPECT_NE(j["error"].get<std::string>().find("--output is required"), std::string::npos) << j;
  EXPECT_FALSE(j.contains("file"));
  ASSERT_EQ(runCli("-q build boxes " + dir.file("room.boxes") + " -o " + dir.file("room.nrrd")).exitCode, 0);
  j = runJson("navigate " + dir.file("room.nrrd") + " -o " + dir.file("nav"), 2, "navigate");
  EXPECT_NE(j["error"].get<std::string>().find("--exit"), std::string::npos) << j;
  j = runJson("fly", 2, "");
  EXPECT_TRUE(j["command"].is_null());

  // 3: a box script with an error on line 2, named with its line.
  voxnav::test::writeText(dir.file("bad.boxes"), "grid(size = (2, 2, 1), voxel = 0.1)\nadd box((0, 0, 0), (2, 2))\n");
  j = runJson("build boxes " + dir.file("bad.boxes") + " -o " + dir.file("bad.nrrd"), 3, "build boxes");
  EXPECT_EQ(j["file"], dir.file("bad.boxes"));
  EXPECT_EQ(j["line"], 2);
  EXPECT_NE(j["error"].get<std::string>().find(dir.file("bad.boxes") + ":2:"), std::string::npos) << j;
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.nrrd")));

  // 4: a grid of 10^9 voxels against a budget of 1 MB.
  voxnav::test::writeText(dir.file("big.boxes"), "grid(size = (100, 100, 100), voxel = 0.1)\nadd box((0, 0, 0), (1, 1, 1))\n");
  j = runJson("--max-memory 1M build boxes " + dir.file("big.boxes") + " -o " + dir.file("big.nrrd"), 4, "build boxes");
  EXPECT_NE(j["error"].get<std::string>().find("memory"), std::string::npos) << j;
}
