#pragma once
/// \file box_script.h
/// \brief Box scripts: models written by hand as the paper's apartment was, as a sequence of
///        axis-aligned boxes OR-ed into (`add`) or SUBTRACTed from (`sub`) a voxel grid.
///
/// The language (grammar and examples in docs/formats.md):
/// \code
///   # a room with a window, 5 cm voxels
///   grid(size = (6, 4, 3), voxel = 5cm)
///   let t = 0.2                                  # variables, numbers with units (m cm mm ft in)
///   add box((0, 0, 0), (6, 4, t))                # floor slab: two opposite corners in metres
///   part wall_x(x0, x1, y, h, sill = 0.9)        # a reusable part with a default argument
///     add box((x0, y, t), (x1, y + t, h))
///     sub box((x0 + 1, y, sill), (x0 + 2.2, y + t, 2.1))   # the window opening
///   end
///   use wall_x(0, 6, 0, 3)
///   add stairs(start = (1, 1, t), direction = "+x", rise = 0.2, tread = 0.25, width = 1, count = 4)
///   for i = 0 to 3
///     add box((4 + i * 0.5, 3, t), (4.3 + i * 0.5, 3.3, 0.65))
///   end
///   include "furniture.boxes"                    # relative to this file
/// \endcode
///
/// A voxel belongs to a box when its centre lies in the half-open box [min, max) (per axis), so
/// boxes that share a face never overlap and a box whose edges sit on voxel boundaries covers
/// exactly the voxels between them. Operations apply in script order.
///
/// A script is a program, so it is evaluated within stated limits (BoxScriptLimits): whatever a
/// file holds, evaluation ends, in bounded time, stack and memory, with a model or an InputError
/// at the file, line and column where a limit was reached. Parsing and evaluation recurse only
/// into nesting (parentheses, calls, blocks), which is capped; a flat chain `1 + 1 + ...` is one
/// node evaluated in a loop, and a run of unary signs folds into one.

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <voxnav/builders/readers.h>
#include <voxnav/core/grid_geometry.h>
#include <voxnav/core/operator.h>
#include <voxnav/core/voxel_class.h>

namespace voxnav {

/// Where a statement stands in a script (1-based line and column).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// One box operation after the script has been evaluated: world metres, min <= max per axis.
struct BoxOperation {
  bool subtract = false;
  Eigen::Vector3d min{0, 0, 0};
  Eigen::Vector3d max{0, 0, 0};
  SourceLocation where;
};

/// The evaluated script: the grid and the boxes in order.
struct BoxProgram {
  GridGeometry geometry;
  std::vector<BoxOperation> operations;
  std::vector<std::string> files;  ///< the script and every file it included, in order of first use
};

/// Nesting depth, each kind counted on its own: parentheses (groups, vectors, calls) inside one
/// another and blocks (`part`, `for`) inside one another, when parsed; and, when run, `for` loops,
/// part uses and includes inside one another. The apartment nests 3 deep; 256 leaves room for any generator and
/// keeps the recursion within 64 KB of parser frames, far below a thread's stack (8 MB, less under
/// AddressSanitizer).
inline constexpr int kBoxScriptMaxDepth = 256;
/// Loop passes and part uses executed over the whole evaluation. A building takes thousands (the
/// apartment 48; an office tower's repeated floors, rooms and windows, a few hundred thousand); 10
/// million is 20 times that and about a second of evaluation, so a runaway nest of loops stops in
/// seconds instead of running for ever.
inline constexpr std::size_t kBoxScriptMaxIterations = 10'000'000;
/// Boxes produced (each `add`/`sub box`, each step of a `stairs`). The apartment has 212, a large
/// office floor a few thousand; a million boxes hold about 100 MB (BoxOperation with its source
/// location) and rasterize in seconds on a building-size grid.
inline constexpr std::size_t kBoxScriptMaxBoxes = 1'000'000;
/// Bytes of the script and every file it includes, together. A million boxes written out is about
/// 50 MB; 64 MiB bounds the tokens (about 1.5 times the text in memory) and the parse.
inline constexpr std::size_t kBoxScriptMaxBytes = std::size_t{64} << 20;

/// The limits evaluateBoxScript() works within; the defaults are the constants above (tests lower
/// them to reach each in a few milliseconds).
struct BoxScriptLimits {
  int maxDepth = kBoxScriptMaxDepth;
  std::size_t maxIterations = kBoxScriptMaxIterations;
  std::size_t maxBoxes = kBoxScriptMaxBoxes;
  std::size_t maxBytes = kBoxScriptMaxBytes;
};

/// Reads a script file: its text, or nullopt when it cannot be read (readers.h). io::tryReadTextFile
/// reads from disk; the demo passes one that serves the scripts embedded in the program.
using BoxScriptReader = TextReader;

/// Parses and evaluates a box script. Throws InputError("file:line:column: message") for any
/// lexical, syntax or evaluation error (the first one found) and for a limit reached (`limits`:
/// nesting, iterations, boxes, bytes); MemoryLimitError when the grid it defines would not fit
/// the memory budget (checkedGridDims, core/grid_geometry.h).
/// \param[in] text   the script
/// \param[in] name   the file name used in messages and to resolve `include` (relative to its directory)
/// \param[in] reader how `include`d files are read (none: every include fails as unreadable);
///                   io::tryReadTextFile reads regular files only, so `include "/dev/zero"` fails
/// \param[in] limits the limits of the evaluation (BoxScriptLimits)
[[nodiscard]] BoxProgram evaluateBoxScript(const std::string& text, const std::string& name,
                                           const BoxScriptReader& reader = {}, const BoxScriptLimits& limits = {});
/// Reads `path` through `reader` and evaluates it (its includes through the same reader);
/// InputError("PATH: cannot open box script") when it cannot be read.
/// \param[in] path   the script file
/// \param[in] reader e.g. io::tryReadTextFile; std::invalid_argument when empty
[[nodiscard]] BoxProgram evaluateBoxScriptFile(const std::string& path, const BoxScriptReader& reader,
                                               const BoxScriptLimits& limits = {});

/// Rasterizes the operations into a model (0 air, 1 hard), in order. Boxes partly outside the
/// grid are clipped. Cost: O(voxels covered by the boxes), rows filled with memset-like runs.
/// \param[out] clippedBoxes when not null, the number of boxes that reached outside the grid
[[nodiscard]] VoxelModel rasterizeBoxes(const BoxProgram& program, std::size_t* clippedBoxes = nullptr);

/// The operator form (core/operator.h): set the script, compute the model (evaluateBoxScript()
/// and rasterizeBoxes() do the work).
class BoxScriptBuilder : public Operator {
 public:
  using Ptr = std::shared_ptr<BoxScriptBuilder>;
  using ConstPtr = std::shared_ptr<const BoxScriptBuilder>;

  /// The script file `path`, read at compute() time through `reader` (e.g. io::tryReadTextFile),
  /// as are its includes.
  void setInputFile(const std::string& path, BoxScriptReader reader) {
    path_ = path;
    text_.clear();
    haveText_ = false;
    haveFile_ = true;
    reader_ = std::move(reader);
  }
  /// A script given as text; `name` is used in messages and to resolve `include`; `reader` serves
  /// its includes (none: includes fail as unreadable).
  void setScript(const std::string& text, const std::string& name = "<script>", BoxScriptReader reader = {}) {
    text_ = text;
    path_ = name;
    haveText_ = true;
    haveFile_ = false;
    reader_ = std::move(reader);
  }
  /// Checks that a script was set (std::logic_error naming the class) and that a file's path is
  /// not empty (std::invalid_argument naming the parameter 'path'). compute() calls it.
  void validate() const;
  /// Validates, evaluates and rasterizes; `model` is overwritten. Throws InputError for errors in
  /// the script, MemoryLimitError when the grid would not fit.
  void compute(VoxelModel& model);
  /// The evaluated program of the last compute().
  [[nodiscard]] const BoxProgram& program() const { return program_; }
  [[nodiscard]] std::size_t clippedBoxes() const { return clipped_; }
  [[nodiscard]] const char* className() const override { return "BoxScriptBuilder"; }

 private:
  std::string path_, text_;
  bool haveText_ = false;
  bool haveFile_ = false;
  BoxScriptReader reader_;
  BoxProgram program_;
  std::size_t clipped_ = 0;
};

}  // namespace voxnav
