/// \file cmd_info.cpp
/// \brief `voxnav info FILE`: what a model, label or field file holds.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include <voxnav/core/errors.h>
#include <voxnav/io/e57.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/scan_file.h>

#include <CLI/CLI.hpp>

#include "cli.h"
#include "json_summary.h"
#include "mesh_source.h"

namespace voxnav::cli {
namespace {

const char* typeName(io::ScalarType t) {
  switch (t) {
    case io::ScalarType::UInt8: return "uint8";
    case io::ScalarType::UInt16: return "uint16";
    case io::ScalarType::UInt32: return "uint32";
    case io::ScalarType::Float32: return "float32";
  }
  return "?";
}

/// Value histogram of an integer grid (only the values that occur).
template <typename T>
nlohmann::json histogram(const DenseGrid<T>& g) {
  std::map<std::uint64_t, std::uint64_t> h;
  for (std::size_t i = 0; i < g.size(); ++i) ++h[g[i]];
  nlohmann::json j = nlohmann::json::object();
  for (auto [v, n] : h) j[std::to_string(v)] = n;
  return j;
}

/// A scan file (.pcd, .ply, .3d, .ptx, .e57): its format, scans, points, misses and poses.
void runScanInfo(Context& ctx, const std::string& path, io::ScanFormat format) {
  std::vector<io::E57ScanInfo> e57;
  const std::vector<ScanCloud> scans = format == io::ScanFormat::E57 ? io::readE57(path, &e57) : io::readScans(path);
  addInput(ctx.summary, path, FileKind::Scan);
  ctx.summary["format"] = io::scanFormatName(format);
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const ScanCloud& s = scans[i];
    const Eigen::Quaterniond q = s.pose.orientation.normalized();
    nlohmann::json j = {{"name", s.name},
                        {"returns", s.points.size()},
                        {"misses", s.misses.size()},
                        {"position_m", pointJson(s.pose.position)},
                        {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                        {"max_range_m", s.maxRange}};
    if (!s.points.empty()) {
      Eigen::AlignedBox3f box;
      for (const auto& p : s.points) box.extend(p);
      j["bounds_min_m"] = pointJson(box.min());
      j["bounds_max_m"] = pointJson(box.max());
    }
    if (i < e57.size()) {
      j["fields"] = e57[i].fields;
      j["records"] = e57[i].records;
      j["invalid_records"] = e57[i].invalid;
      j["has_pose"] = e57[i].hasPose;
    }
    list.push_back(j);
  }
  ctx.summary["scans"] = list;
  if (ctx.json || ctx.quiet) return;
  std::printf("%s\n  %s, %zu scan%s\n", path.c_str(), io::scanFormatName(format), scans.size(),
              scans.size() == 1 ? "" : "s");
  for (const auto& j : list) {
    const auto& t = j["position_m"];
    const auto& q = j["quaternion_wxyz"];
    std::printf("  %s: %zu points, %zu misses, pose at (%.3f, %.3f, %.3f) m, rotation (w x y z) "
                "(%.4f, %.4f, %.4f, %.4f)\n",
                j["name"].get<std::string>().c_str(), j["returns"].get<std::size_t>(), j["misses"].get<std::size_t>(),
                t[0].get<double>(), t[1].get<double>(), t[2].get<double>(), q[0].get<double>(), q[1].get<double>(),
                q[2].get<double>(), q[3].get<double>());
    if (j.contains("bounds_min_m")) {
      const auto& lo = j["bounds_min_m"];
      const auto& hi = j["bounds_max_m"];
      std::printf("    bounds (%.3f, %.3f, %.3f) .. (%.3f, %.3f, %.3f) m\n", lo[0].get<double>(), lo[1].get<double>(),
                  lo[2].get<double>(), hi[0].get<double>(), hi[1].get<double>(), hi[2].get<double>());
    }
    if (j.contains("fields")) {
      std::string fields;
      for (const auto& f : j["fields"]) fields += (fields.empty() ? "" : " ") + f.get<std::string>();
      std::printf("    %llu records (%zu invalid), fields: %s\n", j["records"].get<unsigned long long>(),
                  j["invalid_records"].get<std::size_t>(), fields.c_str());
    }
  }
}

bool scanFormatOf(const std::string& path, io::ScanFormat& format) {
  try {
    format = io::scanFormatFromPath(path);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

/// An IFC file: schema, unit, storeys with elevations, products per class (no geometry is made).
void runIfcInfo(Context& ctx, const std::string& path) {
  io::IfcReadOptions census;
  census.geometry = false;
  const io::IfcModel ifc = io::readIfc(path, census);
  addInput(ctx.summary, path, FileKind::Ifc);
  ctx.summary["format"] = "IFC";
  ctx.summary["ifc_schema"] = ifc.schema;
  ctx.summary["length_unit_m"] = ifc.lengthUnitInMetres;
  ctx.summary["storeys"] = storeysJson(ifc);
  ctx.summary["classes"] = ifc.classCounts;
  if (ctx.json || ctx.quiet) return;
  std::size_t products = 0;
  for (const auto& [c, n] : ifc.classCounts) products += n;
  std::printf("%s: %s, length unit %g m, %zu products\n", path.c_str(), ifc.schema.c_str(), ifc.lengthUnitInMetres,
              products);
  for (const io::IfcStorey& s : ifc.storeys) std::printf("  storey '%s' at %.3f m\n", s.name.c_str(), s.elevation);
  for (const auto& [c, n] : ifc.classCounts) std::printf("  %-34s %zu\n", c.c_str(), n);
}

void runInfo(Context& ctx, const std::string& path) {
  if (isIfcFile(path)) {
    runIfcInfo(ctx, path);
    return;
  }
  if (io::ScanFormat format; scanFormatOf(path, format)) {
    runScanInfo(ctx, path, format);
    return;
  }
  const io::NrrdInfo info = io::readNrrdInfo(path);
  const GridGeometry& g = info.geometry;
  const auto classes = info.keyValues.find("voxnav_classes");
  const FileKind kind = info.type == io::ScalarType::Float32 ? FileKind::Field
                        : classes == info.keyValues.end()    ? FileKind::Labels
                        : classes->second == "air/hard"      ? FileKind::Model
                                                             : FileKind::CarvedModel;
  addInput(ctx.summary, path, kind);
  ctx.summary["format"] = "NRRD";
  ctx.summary["scalar_type"] = typeName(info.type);
  ctx.summary["encoding"] = info.encoding == io::NrrdEncoding::Gzip ? "gzip" : "raw";
  ctx.summary["grid"] = gridJson(g);
  ctx.summary["extent_m"] = pointJson(g.extent());
  ctx.summary["voxels"] = g.voxelCount();
  ctx.summary["key_values"] = info.keyValues;
  std::string detail;
  switch (info.type) {
    case io::ScalarType::UInt8: ctx.summary["histogram"] = histogram(io::readNrrd<std::uint8_t>(path)); break;
    case io::ScalarType::UInt16: ctx.summary["histogram"] = histogram(io::readNrrd<std::uint16_t>(path)); break;
    case io::ScalarType::UInt32: ctx.summary["histogram"] = histogram(io::readNrrd<std::uint32_t>(path)); break;
    case io::ScalarType::Float32: {
      const DenseGrid<float> f = io::readNrrd<float>(path);
      float lo = std::numeric_limits<float>::infinity(), hi = -lo;
      std::size_t finite = 0;
      for (float v : f.values()) {
        if (!std::isfinite(v)) continue;
        ++finite;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      ctx.summary["finite_values"] = finite;
      if (finite > 0) {
        ctx.summary["min"] = lo;
        ctx.summary["max"] = hi;
      }
      break;
    }
  }
  if (ctx.json || ctx.quiet) return;
  std::printf("%s\n  %s, %s, %s\n  extent %.3f x %.3f x %.3f m\n", path.c_str(), g.describe().c_str(),
              typeName(info.type), info.encoding == io::NrrdEncoding::Gzip ? "gzip" : "raw", g.extent().x(),
              g.extent().y(), g.extent().z());
  for (const auto& [k, v] : info.keyValues) std::printf("  %s = %s\n", k.c_str(), v.c_str());
  if (ctx.summary.contains("histogram")) {
    std::printf("  values:");
    for (auto& [k, v] : ctx.summary["histogram"].items()) std::printf(" %s: %llu", k.c_str(), v.get<unsigned long long>());
    std::printf("\n");
  } else if (ctx.summary.contains("min")) {
    std::printf("  %zu finite values in [%g, %g]\n", ctx.summary["finite_values"].get<std::size_t>(),
                ctx.summary["min"].get<double>(), ctx.summary["max"].get<double>());
  }
}

}  // namespace

Command addInfoCommand(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand("info", "Show what a model, label or field file (.nrrd), a scan file or an IFC file holds");
  c->add_option("file", *path, "The file: .nrrd, .ifc, or a scan file. " + io::describeScanFormats())
      ->required()
      ->check(CLI::ExistingFile);
  return {c, [path](Context& ctx) { runInfo(ctx, *path); }};
}

}  // namespace voxnav::cli
