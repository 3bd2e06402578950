#pragma once
/// \file json_summary.h
/// \brief The pieces every `voxnav --json` summary is made of, in one place so that the commands
///        cannot drift apart: the envelope (schema_version, command, exit_code, seconds,
///        peak_memory_bytes), the grid object, the input and output file lists, the storey
///        object and the failure object. docs/json.md documents every key; the JSON Schema
///        docs/voxnav-summary.schema.json is what tests/cli/test_cli_json.cpp checks each command against.
///
/// The rules the summaries keep (schema version 1):
/// - a quantity with a unit carries it as a suffix: `_m`, `_m2`, `_s`, `_deg`, `_bytes`, `_px`;
///   counts have none; fractions are plain numbers in [0, 1];
/// - a grid is described by `gridJson`, a point by `pointJson` (`[x, y, z]` in metres, world frame);
/// - files read are in `inputs`, files written in `outputs`, each `{"path", "kind"}` (FileKind);
/// - `seconds` is always an object of steps to durations (s), with `total`; a single duration
///   inside a list item is `<step>_s`;
/// - whatever there can be several of is a list (scans, stations, storeys, floors, routes).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <voxnav/core/errors.h>
#include <voxnav/core/grid_geometry.h>

namespace voxnav::cli {

/// The version of the summary layout; bumped when a key changes meaning or goes away.
inline constexpr int kSummarySchemaVersion = 1;

/// What a file in `inputs` or `outputs` is (its "kind"; the schema lists the names).
enum class FileKind {
  Model,            ///< a voxel model, 0 air / 1 hard (.nrrd)
  CarvedModel,      ///< a carved model, unknown / transparent / hard / inferred (.nrrd)
  Labels,           ///< an integer label grid (.nrrd): navigable space, nearest exit
  Field,            ///< a float32 field (.nrrd): the distance to the nearest exit
  BoxScript,        ///< a box script or a file it includes (.boxes)
  FloorplanConfig,  ///< a floor plan config (.json, docs/floorplans.md)
  MlstructPlan,     ///< an MLStructFP plan (fp.json)
  Image,            ///< an image that is data: a drawing, a slab or walls image, a truth mask
  Mesh,             ///< a triangle mesh read (OBJ, PLY, STL, ...)
  Ifc,              ///< an IFC building model
  SurfaceMesh,      ///< the hard voxels' surface written (.ply)
  PointCloud,       ///< points that are not a scan: voxel centres, the navigable floor, merged returns
  Scan,             ///< a scan file with its pose (.pcd, .ply, .3d, .ptx, .e57)
  RangeImage,       ///< a range image as data (16-bit PNG millimetres, float32 TIFF metres)
  Stations,         ///< a stations CSV (name,x,y,z,yaw,pitch,roll)
  Poses,            ///< a stations CSV of registered poses (register's poses.csv)
  Routes,           ///< routes as GeoJSON or CSV
  Picture,          ///< a PNG for people
  Report,           ///< a Markdown report
  Data,             ///< a JSON file of figures (registration.json, plan.json, study.json)
  Scene,            ///< a 3D scene for viewers (glTF binary, .glb)
  Page,             ///< an interactive page (voxnav view's index.html)
  NavigationResult, ///< a folder written by voxnav navigate (its navigation.json)
};

/// The name of a kind as it appears in the JSON ("model", "carved_model", ...).
[[nodiscard]] const char* fileKindName(FileKind kind);

/// The kind of a file that a command writes under a fixed name, from the name: `*.png` a picture
/// (`*_range.png` a range image), `*.nrrd` labels unless `distance.nrrd` (a field), `routes.*`
/// routes, `*.md` a report, `*.json` data, `*.tiff` a range image, `stations.csv` stations,
/// `poses.csv` poses, `*.pcd`/`*.ply`/`*.e57` a scan unless `merged.pcd` or `navigable_floor.pcd`
/// (a point cloud). For the lists of files the navigation, simulation and registration jobs write.
[[nodiscard]] FileKind fileKindOf(const std::string& name);

/// `[x, y, z]`.
[[nodiscard]] nlohmann::json pointJson(const Eigen::Vector3d& p);
[[nodiscard]] nlohmann::json pointJson(const Eigen::Vector3f& p);

/// `{"dims": [nx, ny, nz], "voxel_size_m": s, "origin_m": [x, y, z]}` (origin: the corner of voxel (0, 0, 0)).
[[nodiscard]] nlohmann::json gridJson(const GridGeometry& g);

/// `{"path": path, "kind": kind}`.
[[nodiscard]] nlohmann::json fileJson(const std::string& path, FileKind kind);

/// Appends to `summary["inputs"]` / `summary["outputs"]` (created as lists when missing).
void addInput(nlohmann::json& summary, const std::string& path, FileKind kind);
void addOutput(nlohmann::json& summary, const std::string& path, FileKind kind);
/// Appends every `dir/name` to `summary["outputs"]`, each of kind fileKindOf(name).
void addOutputs(nlohmann::json& summary, const std::string& dir, const std::vector<std::string>& names);
/// Appends the entries of another summary's "outputs" (the nested jobs of the demos).
void addOutputs(nlohmann::json& summary, const nlohmann::json& outputs);

/// `summary["seconds"][step] = seconds` (the object created when missing).
void setSeconds(nlohmann::json& summary, const std::string& step, double seconds);
/// The sum of the durations in a "seconds" object, `total` aside.
[[nodiscard]] double secondsSum(const nlohmann::json& seconds);

/// One storey: `{"name": name, "floor_z_m": z}`, z null where the storey has no single floor
/// height (navigation's "other levels": stairs and ramps). Callers add what they know of it
/// (`area_m2`, `voxels`, `height_m`).
[[nodiscard]] nlohmann::json storeyJson(const std::string& name, double floorZ);

/// The envelope of a completed command: `summary` with schema_version, command (e.g. "build
/// boxes"), exit_code, peak_memory_bytes and seconds.total added.
[[nodiscard]] nlohmann::json finishedSummary(nlohmann::json summary, const std::string& command, int exitCode,
                                             double totalSeconds);

/// The object a failed run prints with --json: schema_version, command (null when the command
/// line did not get that far), exit_code, error (the message), peak_memory_bytes, and with
/// `input` (an InputError) its file and, when known, line and column.
[[nodiscard]] nlohmann::json failureJson(const std::string& command, int exitCode, const std::string& error,
                                         const InputError* input = nullptr);

}  // namespace voxnav::cli
