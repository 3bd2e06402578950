/// \file cmd_info.cpp
/// \brief `voxnav info FILE`: what a model, label or field file holds.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include <voxnav/core/errors.h>
#include <voxnav/io/nrrd.h>

#include "cli.h"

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

void runInfo(Context& ctx, const std::string& path) {
  const io::NrrdInfo info = io::readNrrdInfo(path);
  const GridGeometry& g = info.geometry;
  ctx.summary["file"] = path;
  ctx.summary["type"] = typeName(info.type);
  ctx.summary["encoding"] = info.encoding == io::NrrdEncoding::Gzip ? "gzip" : "raw";
  ctx.summary["dims"] = {g.dims.x(), g.dims.y(), g.dims.z()};
  ctx.summary["origin"] = {g.origin.x(), g.origin.y(), g.origin.z()};
  ctx.summary["voxel_size"] = g.voxelSize;
  ctx.summary["extent_m"] = {g.extent().x(), g.extent().y(), g.extent().z()};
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
  CLI::App* c = app.add_subcommand("info", "Show what a model, label or field file (.nrrd) holds");
  c->add_option("file", *path, "The file")->required()->check(CLI::ExistingFile);
  return {c, [path](Context& ctx) { runInfo(ctx, *path); }};
}

}  // namespace voxnav::cli
