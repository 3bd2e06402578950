// The fuzz harness bodies (harnesses.h): bytes in, one library reader called, the documented
// refusals (InputError, MemoryLimitError) caught, everything else left to escape. No harness
// touches the disk except its own scratch files: the readers that take a path read a file in a
// per-process directory (/dev/shm when it exists, a RAM disk, so a million executions do not wear
// a real disk), the box script's includes and the MLStructFP reader's text come from memory.

#include "harnesses.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>

#include <unistd.h>

#include <voxnav/builders/box_script.h>
#include <voxnav/builders/floorplan.h>
#include <voxnav/builders/wall_extraction.h>
#include <voxnav/core/errors.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/e57.h>
#include <voxnav/io/nrrd.h>
#include <voxnav/io/ptx.h>
#include <voxnav/io/routes_file.h>
#include <voxnav/io/scan_file.h>
#include <voxnav/io/stations.h>
#include <voxnav/io/threedtk.h>

namespace voxnav::fuzz {

namespace {

/// The per-process scratch directory, made on first use, removed at exit.
class Scratch {
 public:
  Scratch() {
    std::error_code ec;
    std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm")
                                                                               : std::filesystem::temp_directory_path();
    dir_ = base / ("voxnav_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;

  /// Writes `bytes` as `name` in the directory (replacing it) and returns its path.
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw std::runtime_error("fuzz: cannot write " + path);
    return path;
  }
  void remove(const std::string& name) const {
    std::error_code ec;
    std::filesystem::remove(dir_ / name, ec);
  }

 private:
  std::filesystem::path dir_;
};

const Scratch& scratch() {
  static const Scratch instance;
  return instance;
}

std::string bytesOf(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `body`; the documented refusals of bad input are the clean outcome.
template <typename Body>
int refusalsAreClean(Body&& body) {
  try {
    body();
  } catch (const InputError&) {
  } catch (const MemoryLimitError&) {
  }
  return 0;
}

/// Reads `path` as a scan file (readScans) and as a point cloud (readPointCloud).
void readCloudBothWays(const std::string& path) {
  refusalsAreClean([&] { (void)io::readScans(path); });
  refusalsAreClean([&] {
    Eigen::Vector3f viewpoint;
    Eigen::Quaternionf orientation;
    (void)io::readPointCloud(path, &viewpoint, &orientation);
  });
}

template <typename T>
void readNrrdAs(const std::string& path) {
  std::map<std::string, std::string> keyValues;
  (void)io::readNrrd<T>(path, &keyValues);
}

}  // namespace

std::vector<std::string> splitParts(const std::string& text, std::size_t maxParts) {
  std::vector<std::string> parts;
  const std::string separator = kFuzzSeparator;
  std::size_t start = 0;
  while (parts.size() + 1 < maxParts) {
    const std::size_t at = text.find(separator, start);
    if (at == std::string::npos) break;
    parts.push_back(text.substr(start, at - start));
    start = at + separator.size();
  }
  parts.push_back(text.substr(start));
  return parts;
}

int fuzzBoxScript(const std::uint8_t* data, std::size_t size) {
  // The main script and up to three includable files, served from memory as /fuzz/part<i>.box
  // (part0 is the main script itself, so `include "part0.box"` is a cycle).
  const std::vector<std::string> parts = splitParts(bytesOf(data, size), 4);
  std::map<std::string, std::string> files;
  for (std::size_t i = 0; i < parts.size(); ++i) files["/fuzz/part" + std::to_string(i) + ".box"] = parts[i];
  const BoxScriptReader reader = [&files](const std::string& path) -> std::optional<std::string> {
    const auto it = files.find(std::filesystem::path(path).lexically_normal().string());
    if (it == files.end()) return std::nullopt;
    return it->second;
  };
  return refusalsAreClean([&] {
    const BoxProgram program = evaluateBoxScript(parts[0], "/fuzz/part0.box", reader);
    // Rasterized when small (cheap) or over the budget (refused before allocation, as readers
    // should); a grid of 2^20 voxels up to the budget is skipped: filling it costs milliseconds
    // and reaches no parser code.
    const std::size_t voxels = program.geometry.voxelCount();
    if (voxels <= (std::size_t{1} << 20) || voxels > kFuzzMemoryLimit) (void)rasterizeBoxes(program);
  });
}

int fuzzNrrd(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch().write("fuzz.nrrd", bytesOf(data, size));
  return refusalsAreClean([&] {
    const io::NrrdInfo info = io::readNrrdInfo(path);
    switch (info.type) {
      case io::ScalarType::UInt8: (void)io::readModel(path); break;
      case io::ScalarType::UInt16: readNrrdAs<std::uint16_t>(path); break;
      case io::ScalarType::UInt32: readNrrdAs<std::uint32_t>(path); break;
      case io::ScalarType::Float32: readNrrdAs<float>(path); break;
    }
  });
}

int fuzzPcd(const std::uint8_t* data, std::size_t size) {
  readCloudBothWays(scratch().write("fuzz.pcd", bytesOf(data, size)));
  return 0;
}

int fuzzPly(const std::uint8_t* data, std::size_t size) {
  readCloudBothWays(scratch().write("fuzz.ply", bytesOf(data, size)));
  return 0;
}

int fuzzE57(const std::uint8_t* data, std::size_t size) {
  // Every page's CRC-32C made right before the read: a mutated byte would otherwise end nearly
  // every input at the checksum test (covered by test_e57), never reaching the XML and the
  // binary sections behind it.
  std::vector<std::uint8_t> bytes(data, data + size);
  io::fixE57PageChecksums(bytes);
  const std::string path =
      scratch().write("fuzz.e57", std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  return refusalsAreClean([&] {
    std::vector<io::E57ScanInfo> info;
    (void)io::readE57(path, &info);
  });
}

int fuzzPtx(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch().write("fuzz.ptx", bytesOf(data, size));
  return refusalsAreClean([&] { (void)io::readPtx(path); });
}

int fuzzThreeDtk(const std::uint8_t* data, std::size_t size) {
  // scan000.3d, then scan000.pose, then config.ini; a missing part is a missing file.
  const std::vector<std::string> parts = splitParts(bytesOf(data, size), 3);
  const std::string path = scratch().write("scan000.3d", parts[0]);
  if (parts.size() > 1) scratch().write("scan000.pose", parts[1]);
  else scratch().remove("scan000.pose");
  if (parts.size() > 2) scratch().write("config.ini", parts[2]);
  else scratch().remove("config.ini");
  return refusalsAreClean([&] { (void)io::readThreeDtkScan(path); });
}

int fuzzStations(const std::uint8_t* data, std::size_t size) {
  return refusalsAreClean([&] { (void)io::parseStations(bytesOf(data, size), "fuzz.csv"); });
}

int fuzzFloorplanConfig(const std::uint8_t* data, std::size_t size) {
  return refusalsAreClean([&] { (void)parseFloorplanConfig(bytesOf(data, size), "fuzz.json"); });
}

int fuzzMlstruct(const std::uint8_t* data, std::size_t size) {
  const std::string text = bytesOf(data, size);
  const TextReader reader = [&text](const std::string& path) -> std::optional<std::string> {
    if (path != "/fuzz/fp.json") return std::nullopt;
    return text;
  };
  return refusalsAreClean([&] { (void)readMlstructPlans("/fuzz/fp.json", reader); });
}

int fuzzRoutes(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch().write("fuzz.geojson", bytesOf(data, size));
  return refusalsAreClean([&] {
    (void)io::readRoutesGeoJson(path, "smoothed");
    (void)io::readRoutesGeoJson(path, "descent");
  });
}

const std::vector<Harness>& harnesses() {
  static const std::vector<Harness> all = {
      {"box_script", fuzzBoxScript}, {"nrrd", fuzzNrrd},         {"pcd", fuzzPcd},
      {"ply", fuzzPly},              {"e57", fuzzE57},           {"ptx", fuzzPtx},
      {"threedtk", fuzzThreeDtk},    {"stations", fuzzStations}, {"floorplan_config", fuzzFloorplanConfig},
      {"mlstruct", fuzzMlstruct},    {"routes", fuzzRoutes},
  };
  return all;
}

}  // namespace voxnav::fuzz
