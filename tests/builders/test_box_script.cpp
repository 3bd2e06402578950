#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <voxnav/builders/box_script.h>
#include <voxnav/io/text_file.h>
#include <voxnav/core/errors.h>

using namespace voxnav;

namespace {
VoxelModel build(const std::string& script) {
  BoxScriptBuilder b;
  b.setScript(script, "t.boxes");
  VoxelModel m;
  b.compute(m);
  return m;
}

/// The message of the InputError a broken script raises ("" when it raises none).
std::string errorOf(const std::string& script) {
  try {
    (void)evaluateBoxScript(script, "bad.boxes");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(BoxScript, GridFromSizeInMetresOrDims) {
  const BoxProgram a = evaluateBoxScript("grid(size = (10.4, 12, 4.9), voxel = 5cm)\n", "a");
  EXPECT_EQ(a.geometry.dims, Eigen::Vector3i(208, 240, 98));
  EXPECT_DOUBLE_EQ(a.geometry.voxelSize, 0.05);
  const BoxProgram b = evaluateBoxScript("grid(dims = (3, 4, 5), voxel = 0.1, origin = (1, 2, -1))", "b");
  EXPECT_EQ(b.geometry.dims, Eigen::Vector3i(3, 4, 5));
  EXPECT_EQ(b.geometry.origin, Eigen::Vector3d(1, 2, -1));
}

TEST(BoxScript, BoxCoversTheVoxelsWhoseCentresItContains) {
  // A 0.2 x 0.1 x 0.05 box on voxel boundaries covers exactly 4 x 2 x 1 voxels of 5 cm.
  const VoxelModel m = build("grid(dims = (10, 10, 10), voxel = 0.05)\nadd box((0.05, 0.1, 0), (0.25, 0.2, 0.05))\n");
  EXPECT_EQ(m.count(kHard), 8u);
  EXPECT_EQ(m.at(1, 2, 0), kHard);
  EXPECT_EQ(m.at(4, 3, 0), kHard);
  EXPECT_EQ(m.at(5, 3, 0), kAir);
  EXPECT_EQ(m.at(0, 2, 0), kAir);
  // Corners may be given in any order.
  EXPECT_EQ(build("grid(dims = (10, 10, 10), voxel = 0.05)\nadd box((0.25, 0.2, 0.05), (0.05, 0.1, 0))").count(kHard), 8u);
}

TEST(BoxScript, SubtractAppliesInOrder) {
  const VoxelModel m = build(
      "grid(dims = (10, 1, 10), voxel = 1)\n"
      "add box((0, 0, 0), (10, 1, 10))\n"
      "sub box((2, 0, 2), (4, 1, 5))   # a window: 2 x 3 voxels\n"
      "add box((3, 0, 3), (4, 1, 4))   # partly refilled\n");
  EXPECT_EQ(m.count(kAir), 5u);
  EXPECT_EQ(m.at(3, 0, 3), kHard);
  EXPECT_EQ(m.at(2, 0, 2), kAir);
}

TEST(BoxScript, BoxesOutsideTheGridAreClippedAndCounted) {
  BoxScriptBuilder b;
  b.setScript("grid(dims = (4, 4, 4), voxel = 1)\nadd box((-5, -5, -5), (1, 1, 1))\nadd box((10, 10, 10), (12, 12, 12))\n");
  VoxelModel m;
  b.compute(m);
  EXPECT_EQ(m.count(kHard), 1u);
  EXPECT_EQ(b.clippedBoxes(), 2u);
}

TEST(BoxScript, StairsRiseOneStepPerTread) {
  // 4 steps of 0.2 m rise and 0.25 m tread towards +x, 1 m wide, on 5 cm voxels.
  const VoxelModel m = build(
      "grid(dims = (40, 40, 40), voxel = 0.05)\n"
      "add stairs(start = (0.5, 0.5, 0), direction = \"+x\", rise = 0.2, tread = 0.25, width = 1, count = 4)\n");
  // Volume: width 20 voxels x tread 5 voxels x (4 + 8 + 12 + 16) voxels high.
  EXPECT_EQ(m.count(kHard), 20u * 5u * 40u);
  EXPECT_EQ(m.at(10, 10, 3), kHard);   // first step, top voxel
  EXPECT_EQ(m.at(10, 10, 4), kAir);    // above the first step
  EXPECT_EQ(m.at(29, 29, 15), kHard);  // last step, top voxel
  EXPECT_EQ(m.at(30, 10, 0), kAir);    // beyond the last tread
  const VoxelModel down = build(
      "grid(dims = (40, 40, 40), voxel = 0.05)\n"
      "add stairs(start = (1.5, 0.5, 0), direction = \"-x\", rise = 0.2, tread = 0.25, width = 1, count = 4)\n");
  EXPECT_EQ(down.count(kHard), 20u * 5u * 40u);
  EXPECT_EQ(down.at(29, 10, 3), kHard);
  EXPECT_EQ(down.at(29, 10, 4), kAir);
}

TEST(BoxScript, VariablesVectorsUnitsAndFunctions) {
  const BoxProgram p = evaluateBoxScript(
      "grid(dims = (100, 100, 100), voxel = 0.1)\n"
      "let a = (1, 2, 3)\n"
      "let h = 250cm + 2 * 10mm\n"
      "let w = max(1ft, 12in, 0.3)\n"
      "add box(a, a + (h, -a.x, w) / 2)\n",
      "p");
  ASSERT_EQ(p.operations.size(), 1u);
  const auto& op = p.operations[0];
  EXPECT_NEAR(op.max.x(), 1 + 2.52 / 2, 1e-12);
  EXPECT_NEAR(op.min.y(), 1.5, 1e-12);
  EXPECT_NEAR(op.max.y(), 2.0, 1e-12);
  EXPECT_NEAR(op.max.z(), 3 + 0.3048 / 2, 1e-12);
}

TEST(BoxScript, PartsWithDefaultsAndLocalScope) {
  const VoxelModel m = build(
      "grid(dims = (10, 10, 10), voxel = 1)\n"
      "let y = 5\n"
      "part post(x, h = 3)\n"
      "  let top = h            # local to the call\n"
      "  add box((x, y, 0), (x + 1, y + 1, top))\n"
      "end\n"
      "use post(1)\n"
      "use post(x = 3, h = 5)\n");
  EXPECT_EQ(m.count(kHard), 8u);
  EXPECT_EQ(m.at(3, 5, 4), kHard);
  EXPECT_NE(errorOf("grid(dims = (10, 10, 10), voxel = 1)\npart p(a)\n let t = 1\nend\nuse p(1)\nadd box((t, 0, 0), (2, 2, 2))\n"), "");
}

TEST(BoxScript, ForLoopIsInclusive) {
  const VoxelModel m = build(
      "grid(dims = (10, 1, 1), voxel = 1)\n"
      "for i = 0 to 8 step 2\n"
      "  add box((i, 0, 0), (i + 1, 1, 1))\n"
      "end\n");
  EXPECT_EQ(m.count(kHard), 5u);
  EXPECT_EQ(m.at(8, 0, 0), kHard);
  EXPECT_EQ(m.at(1, 0, 0), kAir);
}

TEST(BoxScript, IncludeIsRelativeToTheIncludingFileAndCyclesAreRejected) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("voxnav_boxes_" + std::to_string(::getpid()));
  fs::create_directories(dir / "parts");
  std::ofstream(dir / "main.boxes") << "grid(dims = (4, 4, 4), voxel = 1)\ninclude \"parts/slab.boxes\"\nuse slab(0)\n";
  std::ofstream(dir / "parts" / "slab.boxes") << "part slab(z)\n  add box((0, 0, z), (4, 4, z + 1))\nend\n";
  BoxScriptBuilder b;
  b.setInputFile((dir / "main.boxes").string(), io::tryReadTextFile);
  VoxelModel m;
  b.compute(m);
  EXPECT_EQ(m.count(kHard), 16u);
  EXPECT_EQ(b.program().files.size(), 2u);

  std::ofstream(dir / "a.boxes") << "grid(dims = (4, 4, 4), voxel = 1)\ninclude \"b.boxes\"\n";
  std::ofstream(dir / "b.boxes") << "\ninclude \"a.boxes\"\n";
  try {
    (void)evaluateBoxScriptFile((dir / "a.boxes").string(), io::tryReadTextFile);
    FAIL() << "expected an include cycle error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("include cycle"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 2);
  }
  fs::remove_all(dir);
}

// Broken scripts: the exact message and position.
struct Broken {
  const char* script;
  const char* message;
};

class BoxScriptErrors : public ::testing::TestWithParam<Broken> {};

TEST_P(BoxScriptErrors, ReportFileLineColumnAndWhatWasExpected) {
  EXPECT_EQ(errorOf(GetParam().script), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Messages, BoxScriptErrors,
    ::testing::Values(
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nadx box((0,0,0), (1,1,1))\n",
               "bad.boxes:2:1: unknown statement 'adx' (expected grid, let, add, sub, use, part, for, include or end)"},
        Broken{"add box((0,0,0), (1,1,1))\n", "bad.boxes:1:1: 'add' before 'grid': define the grid first"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nadd box((0,0,0) (1,1,1))\n",
               "bad.boxes:2:17: expected ')' to close the arguments of 'box', found '('"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nadd box((0,0), (1,1,1))\n",
               "bad.boxes:2:9: a vector has 3 components (x, y, z), this one has 2"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nadd box((0,0,0), (1,1,h))\n",
               "bad.boxes:2:23: undefined variable 'h'"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nadd box((0,0,0))\n",
               "bad.boxes:2:1: 'box' needs the argument 'max'"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nadd box((0,0,0), (1,1,1), 3)\n",
               "bad.boxes:2:27: 'box' takes 2 arguments, got 3"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nadd box(1, (1,1,1))\n",
               "bad.boxes:2:1: 'min' must be a vector (x, y, z), got a number"},
        Broken{"grid(size = (1.03, 1, 1), voxel = 0.05)\n",
               "bad.boxes:1:1: grid: size x = 1.03 m is not a positive whole number of 0.05 m voxels"},
        Broken{"grid(voxel = 0.05)\n", "bad.boxes:1:1: grid needs exactly one of 'size' (metres) or 'dims' (voxels)"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\ngrid(dims = (4, 4, 4), voxel = 1)\n",
               "bad.boxes:2:1: the grid is defined twice (first at line 1)"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nlet a = 2 $ 3\n", "bad.boxes:2:11: unexpected character '$'"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nlet a = 2furlongs\n",
               "bad.boxes:2:10: unknown unit 'furlongs' after 2 (use m, cm, mm, ft or in)"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nlet a = 1 / (2 - 2)\n", "bad.boxes:2:11: division by zero"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\npart p(a)\n  add box((a,0,0), (1,1,1))\n",
               "bad.boxes:2:1: 'part' at line 2 has no matching 'end'"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nend\n", "bad.boxes:2:1: 'end' without an open 'part' or 'for'"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nuse wall(1)\n",
               "bad.boxes:2:1: unknown part 'wall' (define it with 'part' before use)"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\npart p(a)\nend\nuse p(b = 1)\n",
               "bad.boxes:4:7: 'p' has no argument 'b' (it takes a)"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nadd stairs((0,0,0), \"up\", 0.2, 0.25, 1, 3)\n",
               "bad.boxes:2:1: stairs: unknown direction \"up\" (expected \"+x\", \"-x\", \"+y\" or \"-y\")"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nadd cone((0,0,0))\n",
               "bad.boxes:2:1: unknown shape 'cone' (expected box or stairs)"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\ninclude \"missing.boxes\"\n",
               "bad.boxes:2:1: cannot open included file 'missing.boxes'"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\ninclude \"unterminated\n", "bad.boxes:2:9: unterminated string"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nlet v = (1, 2, 3) * (1, 1, 1)\n",
               "bad.boxes:2:19: cannot apply '*' to two vectors (only + and -)"},
        Broken{"grid(dims = (4, 4, 4), voxel = 1)\nlet a = 1 2\n",
               "bad.boxes:2:11: expected end of line after the statement, found number 2"},
        Broken{"let x = 1\n", "bad.boxes: the script defines no grid (add a 'grid(...)' statement)"}),
    [](const ::testing::TestParamInfo<Broken>& param) { return "Script" + std::to_string(param.index); });

TEST(BoxScriptBuilder, ComputeWithoutAScriptNamesTheClass) {
  BoxScriptBuilder b;
  VoxelModel m;
  try {
    b.compute(m);
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("BoxScriptBuilder"), std::string::npos);
  }
}

TEST(BoxScriptBuilder, MissingFileIsAnInputErrorNamingIt) {
  try {
    (void)evaluateBoxScriptFile("/nonexistent/x.boxes", io::tryReadTextFile);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/x.boxes: cannot open box script");
  }
}

TEST(BoxScriptBuilder, BadParameterNamesClassAndParameter) {
  BoxScriptBuilder b;
  VoxelModel m;
  try {
    b.compute(m);
    FAIL() << "expected std::logic_error";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "BoxScriptBuilder: no script; call setInputFile() or setScript() first");
  }
  b.setInputFile("", io::tryReadTextFile);
  try {
    b.compute(m);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "BoxScriptBuilder: parameter 'path' (of setInputFile) is empty: give the box script's file");
  }
}

TEST(BoxScriptBuilder, ComputeOverwritesItsOutput) {
  const std::string script = "grid(dims = (4, 4, 4), voxel = 1)\nadd box((0, 0, 0), (4, 4, 1))\n";
  BoxScriptBuilder b;
  b.setScript(script, "t.boxes");
  VoxelModel once, twice;
  b.compute(once);
  b.compute(twice);
  b.compute(twice);
  ASSERT_EQ(once.size(), twice.size());
  EXPECT_TRUE(std::equal(once.data(), once.data() + once.size(), twice.data()));
}
