// Issue 15, the command line's side: bad option values are exit 2 naming the option, output
// folders are made (or refused) before any long work, and the messages, warnings and files say
// what a user needs to know (where the floor is, why a route is missing, which frame the routes
// are in, what the actor presets are, that a scan has no pose, that a run is about to write a lot).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <voxnav/io/nrrd.h>

#include "../common/temp_dir.h"
#include "cli_runner.h"
#include "cli_worlds.h"

using voxnav::test::CliRun;
using voxnav::test::runCli;
using voxnav::test::TempDir;

namespace {

class CliHostile : public ::testing::Test {
 protected:
  /// rooms.nrrd, built once per test.
  std::string rooms() {
    std::ofstream(dir_.file("rooms.boxes")) << voxnav::test::kTwoRooms;
    const CliRun r = runCli("-q build boxes " + dir_.file("rooms.boxes") + " -o " + dir_.file("rooms.nrrd"));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return dir_.file("rooms.nrrd");
  }
  TempDir dir_;
};

/// The number options (type FLOAT) a command's --help lists: lines "  [-x,]--name[,--alias] FLOAT...".
std::vector<std::string> floatOptions(const std::string& command) {
  const CliRun help = runCli(command + " --help");
  std::vector<std::string> names;
  std::istringstream in(help.output);
  for (std::string l; std::getline(in, l);) {
    std::istringstream words(l);
    std::string flags, type;
    words >> flags >> type;
    if (type.rfind("FLOAT", 0) != 0) continue;
    std::istringstream each(flags);
    for (std::string f; std::getline(each, f, ',');) {
      if (f.rfind("--", 0) == 0) {
        names.push_back(f);
        break;
      }
    }
  }
  return names;
}

}  // namespace

TEST_F(CliHostile, NumberOptionsOfEveryCommandRefuseNanAndInfinityNamingThem) {
  // One walk over the option tree (main.cpp) gives every FLOAT option the check; each command's
  // first number option is tried with nan and its last with inf (a process each: the full sweep of
  // ~100 options costs minutes under ASan), and the two the issue names.
  const std::vector<std::string> commands = {"demo",   "build boxes", "build floorplan", "build mesh", "navigate",
                                             "simulate", "render",    "floorplan walls", "floorplan mlstruct",
                                             "register", "carve",     "plan",            "study"};
  std::size_t withNumbers = 0;
  // Options with a range of their own (demo --scan-step) refuse with it; the rest with "not finite".
  const auto expectRefused = [](const std::string& command, const std::string& option, const std::string& bad) {
    const CliRun r = runCli(command + " " + option + " " + bad);
    EXPECT_EQ(r.exitCode, 2) << command << " " << option << " " << bad << "\n" << r.output;
    const bool named = r.output.find(option + ": not a finite number: " + bad) != std::string::npos ||
                       r.output.find(option + ": Value " + bad + " not in range") != std::string::npos;
    EXPECT_TRUE(named) << command << " " << option << "\n" << r.output;
  };
  for (const std::string& c : commands) {
    const std::vector<std::string> options = floatOptions(c);
    if (options.empty()) continue;
    ++withNumbers;
    expectRefused(c, options.front(), "nan");
    expectRefused(c, options.back(), "inf");
  }
  // The help format was read (a format it cannot read would pass the loop vacuously).
  EXPECT_GE(withNumbers, 11u);
  EXPECT_GE(floatOptions("navigate").size(), 6u);
  expectRefused("simulate", "--h-res", "nan");   // was: silently the preset's step
  expectRefused("navigate", "--height", "nan");  // was: accepted
}

TEST_F(CliHostile, MaxMemoryMustBeAPositiveSize) {
  const std::string model = rooms();
  CliRun r = runCli("--max-memory 0 info " + model);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--max-memory must be positive"), std::string::npos) << r.output;
  r = runCli("--max-memory 12X info " + model);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--max-memory: unknown memory unit 'X'"), std::string::npos) << r.output;
}

TEST_F(CliHostile, OutputFoldersAreMadeOrRefusedBeforeAnyWork) {
  const std::string model = rooms();
  const std::string script = dir_.file("rooms.boxes");
  // A missing folder (two levels) is made.
  CliRun r = runCli("-q build boxes " + script + " -o " + dir_.file("new/sub/m.nrrd"));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_.file("new/sub/m.nrrd")));
  // A file in the way, an unwritable place, a folder given as the file: exit 2 naming the option.
  std::ofstream(dir_.file("afile")) << "x";
  r = runCli("build boxes " + script + " -o " + dir_.file("afile/m.nrrd"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("-o: cannot create the folder of '" + dir_.file("afile/m.nrrd") + "': '" + dir_.file("afile") +
                          "' is a file, not a folder"),
            std::string::npos)
      << r.output;
  r = runCli("build boxes " + script + " -o /proc/voxnav-test.nrrd");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("-o: cannot write '/proc/voxnav-test.nrrd'"), std::string::npos) << r.output;
  r = runCli("build boxes " + script + " -o " + dir_.file("new"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("is a folder; give a file name"), std::string::npos) << r.output;
  // simulate and navigate: an output "folder" that is a file is refused before the scene is read.
  std::ofstream(dir_.file("st.csv")) << "name,x,y,z\na,1.5,1.6,1.5\n";
  r = runCli("simulate " + model + " --stations " + dir_.file("st.csv") + " -o " + dir_.file("afile"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("' is a file, not a folder"), std::string::npos) << r.output;
  r = runCli("navigate " + model + " --exit 0.5,1.6,0.1 -o " + dir_.file("afile/nav"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  // carve makes its folder: the scans of one station, carved into a folder that does not exist.
  r = runCli("-q simulate " + model + " --stations " + dir_.file("st.csv") +
             " --scanner demo --h-res 2 --v-res 2 --formats pcd --no-pictures -o " + dir_.file("scans"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = runCli("-q carve " + dir_.file("scans/a.pcd") + " --like " + model + " --no-pictures -o " + dir_.file("carved/c.nrrd"));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_.file("carved/c.nrrd")));
}

TEST_F(CliHostile, AScanWithoutAPoseIsCarvedWithAWarning) {
  const std::string model = rooms();
  // A PLY states no pose: it is carved from the origin, and the user is told.
  std::ofstream(dir_.file("scan.ply")) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                          "property float z\nend_header\n1 1 0.05\n2 1 0.05\n1 2 0.05\n";
  const CliRun r = runCli("carve " + dir_.file("scan.ply") + " --like " + model + " --no-pictures -o " + dir_.file("c.nrrd"));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("voxnav: warning: scan 'scan' in " + dir_.file("scan.ply") + " states no pose"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("--poses FILE.csv"), std::string::npos) << r.output;
}

TEST_F(CliHostile, AnExitFarFromTheFloorSaysWhereTheNearestFloorIs) {
  const std::string model = rooms();
  // 1.5 m above the floor of the west room: the nearest navigable floor voxel is below it.
  CliRun r = runCli("navigate " + model + " --exit 1.51,1.61,3.0 -o " + dir_.file("nav"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("the nearest navigable floor voxel is "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at (1.525, 1.625, 0.075)"), std::string::npos) << r.output;
  // Two rooms without the door: --keep largest keeps one (the rooms are equal: the first), and an
  // exit in the other is reachable with --keep exits or all, which the message says.
  std::ofstream(dir_.file("closed.boxes")) << voxnav::test::kTwoRooms << "add box((3.0, 1.1, 0.1), (3.1, 2.1, 2.2))\n";
  ASSERT_EQ(runCli("-q build boxes " + dir_.file("closed.boxes") + " -o " + dir_.file("closed.nrrd")).exitCode, 0);
  const std::string nav = "navigate " + dir_.file("closed.nrrd") + " -o " + dir_.file("nav2");
  const CliRun west = runCli(nav + " --keep largest --exit 1.5,1.6,0.1");
  const CliRun east = runCli(nav + " --keep largest --exit 4.6,1.6,0.1");
  const CliRun& refused = west.exitCode == 0 ? east : west;
  EXPECT_NE(west.exitCode == 0, east.exitCode == 0) << west.output << east.output;
  EXPECT_EQ(refused.exitCode, 2) << refused.output;
  EXPECT_NE(refused.output.find("a floor component that was not kept lies 0.0"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("--keep all"), std::string::npos) << refused.output;
}

TEST_F(CliHostile, RoutesGeoJsonIsInMillimetresStatesItsFrameAndListsUnroutedStarts) {
  const std::string model = rooms();
  CliRun r = runCli("navigate " + model + " --exit 0.5,1.6,0.1 --from 5.5,0.4,0.1 --from 40,40,1 --no-pictures -o " +
                    dir_.file("nav"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("voxnav: warning: route 1 from (40.000, 40.000, 1.000) reaches no exit: the start lies outside the model"),
            std::string::npos)
      << r.output;
  std::ifstream in(dir_.file("nav/routes.geojson"));
  const nlohmann::json j = nlohmann::json::parse(in);
  // GDAL reads a crs member: a local engineering system, not WGS 84 degrees.
  EXPECT_NE(j["crs"]["properties"]["name"].get<std::string>().find("LOCAL_CS[\"voxnav local frame\""), std::string::npos);
  EXPECT_EQ(j["voxnav_frame"]["kind"], "local");
  ASSERT_EQ(j["voxnav_unrouted"].size(), 1u);
  EXPECT_EQ(j["voxnav_unrouted"][0]["route"], 1);
  EXPECT_EQ(j["voxnav_unrouted"][0]["reason"], "the start lies outside the model");
  // Every coordinate is a whole number of millimetres (no 0.049999999999999996).
  std::size_t coordinates = 0;
  for (const auto& f : j["features"]) {
    const auto& c = f["geometry"]["coordinates"];
    const auto check = [&](const nlohmann::json& p) {
      for (const auto& v : p) {
        const double mm = v.get<double>() * 1000.0;
        EXPECT_NEAR(mm, std::round(mm), 1e-6) << v;
        ++coordinates;
      }
    };
    if (f["geometry"]["type"] == "Point") check(c);
    else for (const auto& p : c) check(p);
  }
  EXPECT_GT(coordinates, 30u);

  // Georeferenced: the model's x axis points north (rotation 90 degrees) from (500000, 5700000, 40).
  r = runCli("-q navigate " + model + " --exit 0.5,1.6,0.1 --no-pictures --georef 500000,5700000,40,90 --epsg 25832 -o " +
             dir_.file("geo"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::ifstream gin(dir_.file("geo/routes.geojson"));
  const nlohmann::json g = nlohmann::json::parse(gin);
  EXPECT_EQ(g["crs"]["properties"]["name"], "urn:ogc:def:crs:EPSG::25832");
  EXPECT_EQ(g["voxnav_frame"]["epsg"], 25832);
  const auto& exit = g["features"].back();
  ASSERT_EQ(exit["geometry"]["type"], "Point");
  const auto& local = exit["properties"]["requested"];
  // requested (0.5, 1.6, 0.1) -> E = 500000 - 1.6, N = 5700000 + 0.5, H = 40.1.
  EXPECT_NEAR(local[0].get<double>(), 499998.4, 1e-6);
  EXPECT_NEAR(local[1].get<double>(), 5700000.5, 1e-6);
  EXPECT_NEAR(local[2].get<double>(), 40.1, 1e-6);
  EXPECT_EQ(runCli("navigate " + model + " --exit 0.5,1.6,0.1 --georef 1,2,3,4,5 -o " + dir_.file("geo")).exitCode, 2);
  EXPECT_EQ(runCli("navigate " + model + " --exit 0.5,1.6,0.1 --epsg 7 -o " + dir_.file("geo")).exitCode, 2);
}

TEST_F(CliHostile, DistanceFieldFilesHoldNanWhereNoExitIsReached) {
  const std::string model = rooms();
  ASSERT_EQ(runCli("-q navigate " + model + " --exit 0.5,1.6,0.1 --no-pictures -o " + dir_.file("nav")).exitCode, 0);
  const auto field = voxnav::io::readNrrd<float>(dir_.file("nav/distance.nrrd"));
  std::size_t nan = 0, finite = 0, inf = 0;
  for (std::size_t i = 0; i < field.size(); ++i) {
    const float d = field[i];
    nan += std::isnan(d) ? 1 : 0;
    inf += std::isinf(d) ? 1 : 0;
    finite += std::isfinite(d) ? 1 : 0;
  }
  EXPECT_EQ(inf, 0u);
  EXPECT_GT(nan, finite);  // the walls, the slab and the air above the layer
  EXPECT_GT(finite, 1000u);
  std::ifstream in(dir_.file("nav/distance.nrrd"), std::ios::binary);
  std::string header(2048, '\0');
  in.read(header.data(), static_cast<std::streamsize>(header.size()));
  EXPECT_NE(header.find("voxnav_unreached:=nan"), std::string::npos) << header;
}

TEST_F(CliHostile, TheActorPresetsValuesAreInTheHelp) {
  for (const char* command : {"navigate", "plan"}) {
    const CliRun r = runCli(std::string(command) + " --help");
    EXPECT_NE(r.output.find("pedestrian (height 1.80 m, clearance 0.20 m, step 0.25 m, layer 0.30 m)"), std::string::npos) << command;
    EXPECT_NE(r.output.find("wheelchair (height 1.50 m, clearance 0.40 m, step 0.05 m, layer 0.10 m)"), std::string::npos) << command;
    EXPECT_NE(r.output.find("child (height 1.20 m, clearance 0.15 m, step 0.20 m, layer 0.25 m)"), std::string::npos) << command;
  }
}

TEST_F(CliHostile, SimulateWarnsWithAnEstimateBeforeWritingHundredsOfMegabytes) {
  const std::string model = rooms();
  std::ofstream(dir_.file("st.csv")) << "name,x,y,z\na,1.5,1.6,1.5\nb,4.6,1.6,1.5\n";
  // Two terrestrial scans (3600 x 1800 beams) in every format: about 750 MB. The memory limit then
  // stops the run before it simulates (exit 4), after the warning.
  const CliRun r = runCli("--max-memory 300M simulate " + model + " --stations " + dir_.file("st.csv") +
                          " --formats pcd,ply,e57,tiff,png,merged -o " + dir_.file("scans"));
  EXPECT_EQ(r.exitCode, 4) << r.output;
  EXPECT_NE(r.output.find("voxnav: warning: about to write about 7"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--formats with fewer files"), std::string::npos) << r.output;
}

TEST_F(CliHostile, AnIfcFileOfAnotherSchemaSaysWhatToDo) {
  std::ofstream(dir_.file("house.ifc")) << "ISO-10303-21;\nHEADER;\nFILE_SCHEMA(('IFC5'));\nENDSEC;\nDATA;\nENDSEC;\n"
                                           "END-ISO-10303-21;\n";
  const CliRun r = runCli("build mesh " + dir_.file("house.ifc") + " -o " + dir_.file("house.nrrd"));
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find(dir_.file("house.ifc") + ":3: schema 'IFC5' is not one IFC++ reads (IFC2X3, IFC4): export the "
                                                   "model as IFC4 or IFC2X3"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("for `voxnav build mesh`"), std::string::npos) << r.output;
}
