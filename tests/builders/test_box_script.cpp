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

/// The same, with includes read from disk by io::tryReadTextFile.
std::string inputErrorOfFile(const std::string& script) {
  try {
    (void)evaluateBoxScript(script, "bad.boxes", io::tryReadTextFile);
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
               "bad.boxes:2:1: cannot open included file 'missing.boxes' (a missing file, or not a regular file)"},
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
    EXPECT_EQ(std::string(e.what()), "/nonexistent/x.boxes: cannot open box script (a missing file, or not a regular file)");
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

// ---------------------------------------------------------------------------------------------
// Limits instead of crashes (issue 15): each hostile script of the issue, made here, ends with an
// InputError at the place where a limit was reached, in milliseconds and without deep recursion
// (the first case runs under AddressSanitizer's smaller stack too).

namespace {
std::string repeated(const std::string& piece, std::size_t n) {
  std::string out;
  out.reserve(piece.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += piece;
  return out;
}
const std::string kGrid = "grid(dims = (4, 4, 4), voxel = 1)\n";

/// The message of the InputError evaluating `script` with `limits` raises ("" when none).
std::string limitErrorOf(const std::string& script, const BoxScriptLimits& limits = {}) {
  try {
    (void)evaluateBoxScript(script, "bad.boxes", {}, limits);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(BoxScriptLimits, AMillionNestedParenthesesAreRefusedAtTheLevelPastTheLimit) {
  // "let x = " is 8 characters: parenthesis 257 stands in column 8 + 257.
  const std::string script = kGrid + "let x = " + repeated("(", 1000000) + "1" + repeated(")", 1000000) + "\n";
  EXPECT_EQ(limitErrorOf(script),
            "bad.boxes:2:265: parentheses nested more than 256 deep (the limit of box scripts, kBoxScriptMaxDepth)");
}

TEST(BoxScriptLimits, NestingUpToTheLimitIsAccepted) {
  const std::string script = kGrid + "let x = " + repeated("(", 256) + "2" + repeated(")", 256) + "\n" +
                             "add box((0, 0, 0), (x, x, 1))\n";
  const BoxProgram p = evaluateBoxScript(script, "ok.boxes");
  ASSERT_EQ(p.operations.size(), 1u);
  EXPECT_EQ(p.operations[0].max, Eigen::Vector3d(2, 2, 1));
  // Calls count as parentheses too: 300 nested abs() are refused at the 257th.
  EXPECT_EQ(limitErrorOf(kGrid + "let x = " + repeated("abs(", 300) + "1" + repeated(")", 300) + "\n"),
            "bad.boxes:2:1036: parentheses nested more than 256 deep (the limit of box scripts, kBoxScriptMaxDepth)");
}

TEST(BoxScriptLimits, AChainOfAHundredThousandTermsIsEvaluatedWithoutRecursion) {
  // let x = 1 + 1 + ... (100,000 terms) - 99,990 = 10, then a box 10 voxels... clipped to the 4.
  const std::string script = "grid(dims = (20, 1, 1), voxel = 1)\nlet x = 1" + repeated(" + 1", 99999) +
                             " - 99990\nlet y = 2" + repeated(" * 1", 99999) + " / 2\n" +
                             "add box((0, 0, 0), (x, y, 1))\n";
  const BoxProgram p = evaluateBoxScript(script, "chain.boxes");
  ASSERT_EQ(p.operations.size(), 1u);
  EXPECT_EQ(p.operations[0].max, Eigen::Vector3d(10, 1, 1));
  // The operators keep their places: a division by zero at the end of a long chain is reported there.
  EXPECT_EQ(limitErrorOf(kGrid + "let x = 1" + repeated(" * 1", 1000) + " / 0\n"), "bad.boxes:2:4011: division by zero");
}

TEST(BoxScriptLimits, AHundredThousandUnaryMinusSignsFoldIntoOne) {
  const std::string even = kGrid + "let a = " + repeated("-", 100000) + "3\nadd box((0, 0, 0), (a, 1, 1))\n";
  EXPECT_EQ(evaluateBoxScript(even, "signs.boxes").operations.at(0).max.x(), 3.0);
  const std::string odd = kGrid + "let a = " + repeated("-", 99999) + "3\nadd box((a, 0, 0), (1, 1, 1))\n";
  EXPECT_EQ(evaluateBoxScript(odd, "signs.boxes").operations.at(0).min.x(), -3.0);
  // An even run still refuses a string, where the first sign stands.
  EXPECT_EQ(limitErrorOf(kGrid + "let a = " + repeated("-", 1000) + "\"s\"\n"), "bad.boxes:2:9: cannot negate a string");
}

TEST(BoxScriptLimits, AHundredThousandNestedLoopsAreRefusedWhereTheNestingPassesTheLimit) {
  const std::string script = kGrid + repeated("for i = 0 to 1\n", 100000) + repeated("end\n", 100000);
  EXPECT_EQ(limitErrorOf(script),
            "bad.boxes:258:1: blocks ('part', 'for') nested more than 256 deep (the limit of box scripts, kBoxScriptMaxDepth)");
  // 256 nested loops with a box inside (the box's parentheses are counted apart from the blocks) run.
  const std::string deepest = kGrid + repeated("for i = 0 to 0\n", 256) + "add box((0, 0, 0), (1, 1, 1))\n" +
                              repeated("end\n", 256);
  EXPECT_EQ(evaluateBoxScript(deepest, "deep.boxes").operations.size(), 1u);
  // The 10,000 nested "for i = 0 to 1" (2^10000 passes) end the same way, before any pass.
  EXPECT_EQ(limitErrorOf(kGrid + repeated("for i = 0 to 1\n", 10000) + repeated("end\n", 10000)),
            "bad.boxes:258:1: blocks ('part', 'for') nested more than 256 deep (the limit of box scripts, kBoxScriptMaxDepth)");
}

TEST(BoxScriptLimits, LoopPassesAndPartUsesAreCountedOverTheWholeScript) {
  BoxScriptLimits limits;
  limits.maxIterations = 1000;
  // Ten nested loops of two passes each make 2 + 4 + ... + 1024 = 2046 passes: refused at the 'for'
  // of the first loop entered that would take the count past 1000, before its passes run.
  const std::string nested = kGrid + repeated("for i = 0 to 1\n", 10) + repeated("end\n", 10);
  const std::string m = limitErrorOf(nested, limits);
  EXPECT_NE(m.find("bad.boxes:"), std::string::npos) << m;
  EXPECT_NE(m.find(": the script would run more than 1000 loop passes and part uses (the limit of box scripts, "
                   "kBoxScriptMaxIterations; "),
            std::string::npos)
      << m;
  // One loop of 1001 passes is refused before it starts, 1000 run.
  EXPECT_EQ(limitErrorOf(kGrid + "for i = 1 to 1001\nend\n", limits),
            "bad.boxes:2:1: the script would run more than 1000 loop passes and part uses (the limit of box scripts, "
            "kBoxScriptMaxIterations; 0 run before this loop, which adds 1001)");
  EXPECT_EQ(limitErrorOf(kGrid + "for i = 1 to 1000\nend\n", limits), "");
  // Parts that use the next one twice, 20 deep: 2^20 uses without a single loop.
  std::string parts = kGrid + "part p0()\nend\n";
  for (int k = 1; k <= 20; ++k) {
    parts += "part p" + std::to_string(k) + "()\n  use p" + std::to_string(k - 1) + "()\n  use p" +
             std::to_string(k - 1) + "()\nend\n";
  }
  parts += "use p20()\n";
  const std::string partsMessage = limitErrorOf(parts, limits);
  EXPECT_NE(partsMessage.find("loop passes and part uses"), std::string::npos) << partsMessage;
  EXPECT_NE(partsMessage.find("1000 run before this use, which adds 1)"), std::string::npos) << partsMessage;
}

TEST(BoxScriptLimits, BoxesAreCounted) {
  BoxScriptLimits limits;
  limits.maxBoxes = 100;
  EXPECT_EQ(limitErrorOf(kGrid + "for i = 1 to 100\n  add box((0, 0, 0), (1, 1, 1))\nend\n", limits), "");
  EXPECT_EQ(limitErrorOf(kGrid + "for i = 1 to 101\n  add box((0, 0, 0), (1, 1, 1))\nend\n", limits),
            "bad.boxes:3:3: the script makes more than 100 boxes (the limit of box scripts, kBoxScriptMaxBoxes)");
  // A stairs statement makes one box per step.
  EXPECT_EQ(limitErrorOf(kGrid + "add stairs((0,0,0), \"+x\", 0.2, 0.25, 1, 101)\n", limits),
            "bad.boxes:2:1: the script makes more than 100 boxes (the limit of box scripts, kBoxScriptMaxBoxes)");
}

TEST(BoxScriptLimits, IncludedBytesAreCountedAndOnlyRegularFilesAreIncluded) {
  BoxScriptLimits limits;
  limits.maxBytes = 1000;
  const std::string big = "# " + std::string(600, 'x') + "\n";
  const BoxScriptReader reader = [&](const std::string& path) -> std::optional<std::string> {
    if (path == "big.boxes") return big;
    return std::nullopt;
  };
  const std::string once = kGrid + "include \"big.boxes\"\n";
  EXPECT_NO_THROW((void)evaluateBoxScript(once, "main.boxes", reader, limits));
  try {
    (void)evaluateBoxScript(once + "include \"big.boxes\"\n", "main.boxes", reader, limits);
    FAIL() << "expected the byte limit";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "main.boxes:3:1: the script and its includes hold more than 1000 bytes (1280 so far; the "
                           "limit of box scripts, kBoxScriptMaxBytes)");
  }
  // io's reader reads regular files only: /dev/zero (endless) is refused at once, not read.
  EXPECT_EQ(inputErrorOfFile(kGrid + "include \"/dev/zero\"\n"),
            "bad.boxes:2:1: cannot open included file '/dev/zero' (a missing file, or not a regular file)");
}

TEST(BoxScriptLimits, AnAbsurdGridIsAMemoryLimitAtTheGridStatement) {
  try {
    (void)evaluateBoxScript("grid(dims = (1000000, 1000000, 1000000), voxel = 1)\n", "huge.boxes");
    FAIL() << "expected MemoryLimitError";
  } catch (const MemoryLimitError& e) {
    EXPECT_EQ(e.requestedBytes(), std::size_t{1000000000000000000});
    EXPECT_NE(std::string(e.what()).find("the grid of huge.boxes:1: a grid of 1e+06 x 1e+06 x 1e+06 voxels needs 888.18 PB"),
              std::string::npos)
        << e.what();
  }
}
