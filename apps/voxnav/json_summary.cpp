/// \file json_summary.cpp
/// \brief The shared pieces of the `--json` summaries (json_summary.h): file kinds, the grid,
///        file lists, timings, storeys, the envelope and the failure object.

#include "json_summary.h"

#include <cmath>
#include <filesystem>

#include <voxnav/core/memory.h>

namespace voxnav::cli {

const char* fileKindName(FileKind kind) {
  switch (kind) {
    case FileKind::Model: return "model";
    case FileKind::CarvedModel: return "carved_model";
    case FileKind::Labels: return "labels";
    case FileKind::Field: return "field";
    case FileKind::BoxScript: return "box_script";
    case FileKind::FloorplanConfig: return "floorplan_config";
    case FileKind::MlstructPlan: return "mlstruct_plan";
    case FileKind::Image: return "image";
    case FileKind::Mesh: return "mesh";
    case FileKind::Ifc: return "ifc";
    case FileKind::SurfaceMesh: return "surface_mesh";
    case FileKind::PointCloud: return "point_cloud";
    case FileKind::Scan: return "scan";
    case FileKind::RangeImage: return "range_image";
    case FileKind::Stations: return "stations";
    case FileKind::Poses: return "poses";
    case FileKind::Routes: return "routes";
    case FileKind::Picture: return "picture";
    case FileKind::Report: return "report";
    case FileKind::Data: return "data";
    case FileKind::Scene: return "scene";
    case FileKind::Page: return "page";
    case FileKind::NavigationResult: return "navigation_result";
  }
  return "data";
}

FileKind fileKindOf(const std::string& name) {
  const std::filesystem::path p(name);
  const std::string file = p.filename().string(), ext = p.extension().string();
  auto endsWith = [&](const std::string& s) {
    return file.size() >= s.size() && file.compare(file.size() - s.size(), s.size(), s) == 0;
  };
  if (endsWith("_range.png") || ext == ".tiff") return FileKind::RangeImage;
  if (ext == ".png") return FileKind::Picture;
  if (ext == ".nrrd") return endsWith("distance.nrrd") ? FileKind::Field : FileKind::Labels;
  if (endsWith("routes.geojson") || endsWith("routes.csv")) return FileKind::Routes;
  if (ext == ".md") return FileKind::Report;
  if (ext == ".glb") return FileKind::Scene;
  if (ext == ".html") return FileKind::Page;
  if (ext == ".json") return FileKind::Data;
  if (endsWith("poses.csv")) return FileKind::Poses;
  if (ext == ".csv") return FileKind::Stations;
  if (endsWith("merged.pcd") || endsWith("navigable_floor.pcd")) return FileKind::PointCloud;
  return FileKind::Scan;  // .pcd, .ply, .e57
}

nlohmann::json pointJson(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
nlohmann::json pointJson(const Eigen::Vector3f& p) { return pointJson(Eigen::Vector3d(p.cast<double>())); }

nlohmann::json gridJson(const GridGeometry& g) {
  return {{"dims", {g.dims.x(), g.dims.y(), g.dims.z()}},
          {"voxel_size_m", g.voxelSize},
          {"origin_m", pointJson(g.origin)}};
}

nlohmann::json fileJson(const std::string& path, FileKind kind) {
  return {{"path", path}, {"kind", fileKindName(kind)}};
}

namespace {
void appendOnce(nlohmann::json& summary, const char* key, nlohmann::json entry) {
  nlohmann::json& list = summary[key];
  if (!list.is_array()) list = nlohmann::json::array();
  for (const auto& e : list) {
    if (e == entry) return;  // a file listed once, however many steps name it
  }
  list.push_back(std::move(entry));
}
}  // namespace

void addInput(nlohmann::json& summary, const std::string& path, FileKind kind) {
  if (!path.empty()) appendOnce(summary, "inputs", fileJson(path, kind));
}

void addOutput(nlohmann::json& summary, const std::string& path, FileKind kind) {
  if (!path.empty()) appendOnce(summary, "outputs", fileJson(path, kind));
}

void addOutputs(nlohmann::json& summary, const std::string& dir, const std::vector<std::string>& names) {
  for (const std::string& n : names) addOutput(summary, (std::filesystem::path(dir) / n).string(), fileKindOf(n));
}

void addOutputs(nlohmann::json& summary, const nlohmann::json& outputs) {
  if (!outputs.is_array()) return;
  for (const auto& e : outputs) appendOnce(summary, "outputs", e);
}

void setSeconds(nlohmann::json& summary, const std::string& step, double seconds) {
  nlohmann::json& s = summary["seconds"];
  if (!s.is_object()) s = nlohmann::json::object();
  s[step] = seconds;
}

double secondsSum(const nlohmann::json& seconds) {
  double sum = 0.0;
  if (!seconds.is_object()) return sum;
  for (const auto& [k, v] : seconds.items()) {
    if (k != "total" && v.is_number()) sum += v.get<double>();
  }
  return sum;
}

nlohmann::json storeyJson(const std::string& name, double floorZ) {
  return {{"name", name}, {"floor_z_m", std::isfinite(floorZ) ? nlohmann::json(floorZ) : nlohmann::json(nullptr)}};
}

nlohmann::json finishedSummary(nlohmann::json summary, const std::string& command, int exitCode, double totalSeconds) {
  if (!summary.is_object()) summary = nlohmann::json::object();
  for (const char* list : {"inputs", "outputs"}) {
    if (!summary[list].is_array()) summary[list] = nlohmann::json::array();
  }
  summary["schema_version"] = kSummarySchemaVersion;
  summary["command"] = command;
  summary["exit_code"] = exitCode;
  setSeconds(summary, "total", totalSeconds);
  summary["peak_memory_bytes"] = peakResidentBytes();
  return summary;
}

nlohmann::json failureJson(const std::string& command, int exitCode, const std::string& error,
                           const InputError* input) {
  nlohmann::json j = {{"schema_version", kSummarySchemaVersion},
                      {"command", command.empty() ? nlohmann::json(nullptr) : nlohmann::json(command)},
                      {"exit_code", exitCode},
                      {"error", error},
                      {"peak_memory_bytes", peakResidentBytes()}};
  if (input != nullptr) {
    j["file"] = input->file();
    if (input->line() > 0) j["line"] = input->line();
    if (input->column() > 0) j["column"] = input->column();
  }
  return j;
}

}  // namespace voxnav::cli
