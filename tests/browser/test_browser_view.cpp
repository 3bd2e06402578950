// The page of `voxnav view` in a real browser: headless Chromium, driven over the DevTools Protocol
// (cdp_client.h), opens index.html from file:// as a person would (no --allow-file-access-from-files),
// waits for window.voxnav.state === 'ready' and checks what is seen and done there: a picture that is
// not blank and shows the floor's distance colours (window.voxnav.legend), a cut slider and
// setCut() that change the picture and agree with each other, a real mouse click on the floor that
// picks a route, and routeFrom() against the routes `voxnav navigate` wrote for the same starts.
// Pictures are judged on the canvas's pixels that no HTML element (the panel, its legend swatches)
// covers. Any console error, uncaught exception or failed load on the page fails the test.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include <signal.h>

#include <nlohmann/json.hpp>

#include <voxnav/core/image.h>
#include <voxnav/io/image_file.h>
#include <voxnav/io/nrrd.h>

#include "../cli/cli_runner.h"
#include "../cli/cli_worlds.h"
#include "cdp_client.h"

namespace voxnav::test {
namespace {

namespace fs = std::filesystem;

constexpr int kViewWidth = 1000;
constexpr int kViewHeight = 700;
/// How far (per channel) a drawn floor pixel may be from its legend colour: the floor is unlit, so
/// this only absorbs antialiasing and colour-space rounding.
constexpr int kLegendTolerance = 40;
/// Two pixels differ when a channel differs by more than this (ignores dithering noise).
constexpr int kPixelDifference = 24;

/// Writes the viewer page of the navigation output `navDir` into `pageDir` (index.html and what it
/// loads). The only step of these tests that depends on the `voxnav view` command.
CliRun writeViewerPage(const std::string& navDir, const std::string& pageDir) {
  return runCli("-q view " + navDir + " -o " + pageDir);
}

/// True when this build of voxnav lists a `view` command in its help (`voxnav view --help` of a
/// program without it prints the main help with status 0).
bool voxnavHasView() {
  const CliRun help = runCli("--help");
  return help.exitCode == 0 && help.output.find("\n  view ") != std::string::npos;
}

/// One band of window.voxnav.legend: floor at a distance in [from, to) m drawn in `rgb`.
struct FloorBand {
  double from = 0.0, to = 0.0;
  Rgb rgb;
};

std::vector<FloorBand> legendOf(const nlohmann::json& legend) {
  if (!legend.is_array() || legend.empty()) throw CdpError("window.voxnav.legend is not a non-empty array: " + legend.dump());
  std::vector<FloorBand> bands;
  for (const auto& b : legend) {
    if (!b.is_object() || !b.contains("from_m") || !b["from_m"].is_number() || !b.contains("to_m") || !b["to_m"].is_number() ||
        !b.contains("rgb") || !b["rgb"].is_array() || b["rgb"].size() != 3) {
      throw CdpError("a legend entry is not {from_m, to_m, rgb:[r,g,b]} with numbers: " + b.dump());
    }
    FloorBand f;
    f.from = b["from_m"];
    f.to = b["to_m"];
    const auto channel = [&](int k) { return static_cast<std::uint8_t>(std::clamp(b["rgb"][k].get<int>(), 0, 255)); };
    f.rgb = {channel(0), channel(1), channel(2)};
    bands.push_back(f);
  }
  return bands;
}

int colourDistance(Rgb a, Rgb b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

/// The band whose colour is nearest to c when within `tolerance`, else -1.
int bandOf(Rgb c, const std::vector<FloorBand>& legend, int tolerance) {
  int best = -1, bestDistance = tolerance + 1;
  for (std::size_t k = 0; k < legend.size(); ++k) {
    const int d = colourDistance(c, legend[k].rgb);
    if (d < bestDistance) best = static_cast<int>(k), bestDistance = d;
  }
  return best;
}

/// Per pixel of a screenshot, 1 where it shows the 3D scene, 0 where an HTML element of the page
/// (its panel, legend swatches, slider, texts) lies over the canvas: pictures are judged on the
/// scene only (the legend's swatches alone would otherwise pass for a coloured floor).
using SceneMask = std::vector<std::uint8_t>;

double sceneShare(std::size_t n, const SceneMask& scene) {
  const auto pixels = static_cast<std::size_t>(std::count(scene.begin(), scene.end(), 1));
  return static_cast<double>(n) / static_cast<double>(std::max<std::size_t>(pixels, 1));
}

struct PictureStats {
  std::size_t distinctColours = 0;
  double commonestShare = 0.0;  ///< of the scene's pixels, the share of the commonest colour
  double legendShare = 0.0;     ///< of the scene's pixels, the share within kLegendTolerance of a legend colour
};

PictureStats statsOf(const Image& img, const std::vector<FloorBand>& legend, const SceneMask& scene) {
  std::unordered_map<std::uint32_t, std::size_t> counts;
  std::size_t onLegend = 0;
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    if (!scene[i]) continue;
    const Rgb p = img.pixels[i];
    ++counts[(std::uint32_t{p.r} << 16) | (std::uint32_t{p.g} << 8) | p.b];
    if (bandOf(p, legend, kLegendTolerance) >= 0) ++onLegend;
  }
  std::size_t commonest = 0;
  for (const auto& [colour, n] : counts) commonest = std::max(commonest, n);
  return {counts.size(), sceneShare(commonest, scene), sceneShare(onLegend, scene)};
}

/// The share of the scene's pixels that differ between two pictures of the same size.
double differingShare(const Image& a, const Image& b, const SceneMask& scene) {
  if (a.width != b.width || a.height != b.height) return 1.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    n += scene[i] && colourDistance(a.pixels[i], b.pixels[i]) > kPixelDifference ? 1 : 0;
  }
  return sceneShare(n, scene);
}

/// A pixel to click on the floor: the centre of a 9 x 9 patch of scene pixels that all lie within
/// `tolerance` of the same legend colour (not an edge, where a wall or another band is next); of
/// those, the one nearest the picture's centre. x = -1 when there is none.
struct FloorPixel {
  int x = -1, y = -1;
  int band = -1;
};

FloorPixel findFloorPixel(const Image& img, const std::vector<FloorBand>& legend, int tolerance, const SceneMask& scene) {
  std::vector<int> band(img.pixels.size());
  for (std::size_t i = 0; i < img.pixels.size(); ++i) band[i] = scene[i] ? bandOf(img.pixels[i], legend, tolerance) : -1;
  const auto at = [&](int x, int y) {
    return band[static_cast<std::size_t>(x) + static_cast<std::size_t>(img.width) * static_cast<std::size_t>(y)];
  };
  FloorPixel best;
  double bestDistance = 1e300;
  constexpr int r = 4;
  for (int y = r; y < img.height - r; ++y) {
    for (int x = r; x < img.width - r; ++x) {
      const int b = at(x, y);
      if (b < 0) continue;
      const double d = std::hypot(x - img.width / 2.0, y - img.height / 2.0);
      if (d >= bestDistance) continue;
      bool uniform = true;
      for (int dy = -r; dy <= r && uniform; ++dy) {
        for (int dx = -r; dx <= r && uniform; ++dx) uniform = at(x + dx, y + dy) == b;
      }
      if (uniform) best = {x, y, b}, bestDistance = d;
    }
  }
  return best;
}

/// Per legend band, the share of the floor's columns whose distance (the lowest finite value of
/// the column in distance.nrrd, where one stands) lies in [from, to).
std::vector<double> floorShareByBand(const std::string& distanceNrrd, const std::vector<FloorBand>& legend) {
  const DenseGrid<float> field = io::readNrrd<float>(distanceNrrd);
  const Eigen::Vector3i n = field.dims();
  std::vector<double> share(legend.size(), 0.0);
  std::size_t columns = 0;
  for (int y = 0; y < n.y(); ++y) {
    for (int x = 0; x < n.x(); ++x) {
      for (int z = 0; z < n.z(); ++z) {
        const float d = field.at(x, y, z);
        if (!std::isfinite(d)) continue;
        ++columns;
        for (std::size_t k = 0; k < legend.size(); ++k) {
          if (d >= legend[k].from && (d < legend[k].to || (k + 1 == legend.size() && d <= legend[k].to))) share[k] += 1.0;
        }
        break;
      }
    }
  }
  for (double& v : share) v /= static_cast<double>(std::max<std::size_t>(columns, 1));
  return share;
}

/// Per legend band, the share of the scene's pixels nearest to its colour (within kLegendTolerance).
std::vector<double> pixelShareByBand(const Image& img, const std::vector<FloorBand>& legend, const SceneMask& scene) {
  std::vector<std::size_t> n(legend.size(), 0);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    const int b = scene[i] ? bandOf(img.pixels[i], legend, kLegendTolerance) : -1;
    if (b >= 0) ++n[static_cast<std::size_t>(b)];
  }
  std::vector<double> share;
  for (const std::size_t k : n) share.push_back(sceneShare(k, scene));
  return share;
}

/// A route as the page returns it ({reached, distance_m, exit, points}), checked for its shape.
struct PageRoute {
  double distance = 0.0;
  std::string exit;
  std::vector<std::array<double, 3>> points;
};

PageRoute pageRouteOf(const nlohmann::json& j, const std::string& what) {
  const auto bad = [&](const std::string& why) { return CdpError(what + " " + why + ": " + j.dump().substr(0, 600)); };
  if (!j.is_object()) throw bad("is not an object");
  if (!j.contains("reached") || j["reached"] != true) throw bad("is not reached:true");
  if (!j.contains("distance_m") || !j["distance_m"].is_number()) throw bad("has no numeric distance_m");
  if (!j.contains("exit") || !j["exit"].is_string()) throw bad("has no string exit");
  if (!j.contains("points") || !j["points"].is_array() || j["points"].size() < 2) throw bad("has no points array of two or more");
  PageRoute r;
  r.distance = j["distance_m"];
  r.exit = j["exit"];
  for (const auto& p : j["points"]) {
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number()) {
      throw bad("has a point that is not [x,y,z]");
    }
    r.points.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
  }
  return r;
}

using RoutePoints = std::vector<std::array<double, 3>>;

/// The descent polylines of routes.csv (`route,kind,exit,point,x,y,z`), by route number.
std::map<int, RoutePoints> descentsOfCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(in, line);
  if (line != "route,kind,exit,point,x,y,z") throw std::runtime_error(path + ": unexpected header " + line);
  std::map<int, RoutePoints> routes;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string route, kind, exit, point, x, y, z;
    std::getline(s, route, ',');
    std::getline(s, kind, ',');
    std::getline(s, exit, ',');
    std::getline(s, point, ',');
    std::getline(s, x, ',');
    std::getline(s, y, ',');
    std::getline(s, z, ',');
    if (kind == "descent") routes[std::stoi(route)].push_back({std::stod(x), std::stod(y), std::stod(z)});
  }
  return routes;
}

double polylineLength(const RoutePoints& p) {
  double length = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    length += std::hypot(p[i][0] - p[i - 1][0], p[i][1] - p[i - 1][1], p[i][2] - p[i - 1][2]);
  }
  return length;
}

std::string pointText(const std::array<double, 3>& p) {
  std::ostringstream s;
  s.precision(6);
  s << std::fixed << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}

/// The processes (pids) whose command line mentions `text`, zombies included.
std::vector<std::string> processesMentioning(const std::string& text) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream cmd(entry.path() / "cmdline", std::ios::binary);
    const std::string cmdline((std::istreambuf_iterator<char>(cmd)), std::istreambuf_iterator<char>());
    if (cmdline.find(text) != std::string::npos) found.push_back(name);
  }
  return found;
}

/// The zombie children of this process (pids): processes that ended and were not reaped.
std::vector<std::string> zombieChildren() {
  std::vector<std::string> found;
  const std::string self = std::to_string(::getpid());
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line) || line.rfind(')') == std::string::npos) continue;
    std::istringstream rest(line.substr(line.rfind(')') + 1));
    std::string state, ppid;
    rest >> state >> ppid;
    if (state == "Z" && ppid == self) found.push_back(entry.path().filename().string());
  }
  return found;
}

/// The page's route from `start` (x, y, z in m, z up) as window.voxnav.routeFrom returns it.
PageRoute routeFromPage(Page& page, const std::array<double, 3>& start) {
  std::ostringstream call;
  call.precision(17);
  call << "window.voxnav.routeFrom(" << start[0] << ", " << start[1] << ", " << start[2] << ")";
  return pageRouteOf(page.evaluate(call.str(), true), call.str());
}

class Browser : public ::testing::Test {
 protected:
  void SetUp() override {
    chromiumBinary_ = findChromium();
    if (chromiumBinary_.empty()) {
      GTEST_SKIP() << "Chromium is not installed (apt install chromium): set CHROMIUM to its binary or put chromium in PATH";
    }
    std::string pattern = (fs::temp_directory_path() / "voxnav_browser_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) FAIL() << "cannot create a temporary directory " << pattern;
    dir_ = pattern;
  }

  void TearDown() override {
    if (chromium_ && HasFailure()) {
      const std::string log = chromium_->log();
      std::cout << "--- Chromium's log (" << chromium_->logPath() << ") ---\n"
                << (log.empty() ? "(nothing but D-Bus noise)\n" : log);
      if (!chromium_->consoleErrors().empty()) std::cout << "--- the page's errors ---\n" << chromium_->consoleErrorText();
    }
    chromium_.reset();  // kills Chromium before its profile is removed
    if (dir_.empty()) return;
    if (HasFailure()) {
      std::cout << "The test's files are kept in " << dir_.string() << "\n";
    } else {
      std::error_code ec;
      fs::remove_all(dir_, ec);
    }
  }

  [[nodiscard]] std::string file(const std::string& name) const { return (dir_ / name).string(); }

  /// Starts Chromium and opens a page of kViewWidth x kViewHeight on `indexHtml`, waiting until
  /// window.voxnav.state is 'ready' (throws on 'error', on a console error and after 60 s).
  Page openViewer(const std::string& indexHtml) {
    const auto t0 = std::chrono::steady_clock::now();
    chromium_ = std::make_unique<Chromium>(chromiumBinary_, dir_.string(), kViewWidth, kViewHeight);
    Page page(*chromium_, chromium_->openPage());
    page.setViewport(kViewWidth, kViewHeight);
    // The page's own load is measured in a running browser, as a user opens it, not the browser's
    // start: Chromium's GPU process comes up about 1.2-1.5 s after its launch here, and a page
    // opened at once waits for it inside its first frame (bench/bench_view.cpp measures both).
    page.waitForWebGl();
    const double gpuUpSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    page.navigate("file://" + fs::absolute(indexHtml).string());
    page.waitForViewer(60.0);
    std::cout << chromium_->version() << ": the page is ready "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
              << " s after Chromium's start (its WebGL was up after " << gpuUpSeconds << " s)\n";
    return page;
  }

  /// The page's picture now, kept as `<name>.png` in the test's directory (and in
  /// $VOXNAV_SCREENSHOT_DIR when set).
  Image screenshot(Page& page, const std::string& name) {
    const std::string png = page.screenshotPng();
    const std::string path = file(name + ".png");
    std::ofstream(path, std::ios::binary) << png;
    if (const char* docs = std::getenv("VOXNAV_SCREENSHOT_DIR"); docs != nullptr && *docs != '\0') {
      fs::create_directories(docs);
      fs::copy_file(path, fs::path(docs) / (name + ".png"), fs::copy_options::overwrite_existing);
    }
    Image img = io::readImage(path);
    if (img.width != kViewWidth || img.height != kViewHeight) {
      throw CdpError(name + ": the screenshot is " + std::to_string(img.width) + " x " + std::to_string(img.height) +
                     ", not the viewport");
    }
    return img;
  }

  /// Waits (up to 10 s) until window.voxnav.frames exceeds `before`; returns the new count.
  long waitForFrame(Page& page, long before) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (;;) {
      const long now = page.evaluate("window.voxnav.frames").get<long>();
      if (now > before) return now;
      if (std::chrono::steady_clock::now() > deadline) {
        throw CdpError("no frame drawn within 10 s (window.voxnav.frames stays " + std::to_string(now) + ")");
      }
      chromium_->drainEvents(0.05);
    }
  }

  /// Which pixels of the viewport show the canvas, not covered by another visible element (each
  /// element's box grown by 6 px for its shadow).
  SceneMask sceneMask(Page& page) {
    const nlohmann::json boxes = page.evaluate(R"((() => {
      const canvas = document.querySelector('canvas');
      if (!canvas) return null;
      const box = r => [r.left, r.top, r.right, r.bottom];
      const covers = [];
      for (const e of document.body.querySelectorAll('*')) {
        if (e === canvas || e.contains(canvas) || e.tagName === 'SCRIPT') continue;
        const st = getComputedStyle(e);
        if (st.display === 'none' || st.visibility === 'hidden' || Number(st.opacity) === 0) continue;
        for (const r of e.getClientRects()) if (r.width > 0 && r.height > 0) covers.push(box(r));
      }
      return {canvas: box(canvas.getBoundingClientRect()), covers: covers};
    })())");
    if (!boxes.is_object()) throw CdpError("the page has no <canvas>");
    SceneMask scene(static_cast<std::size_t>(kViewWidth) * kViewHeight, 0);
    const auto paint = [&](const nlohmann::json& b, int grow, std::uint8_t value) {
      const int x0 = std::max(0, static_cast<int>(std::floor(b[0].get<double>())) - grow);
      const int y0 = std::max(0, static_cast<int>(std::floor(b[1].get<double>())) - grow);
      const int x1 = std::min(kViewWidth, static_cast<int>(std::ceil(b[2].get<double>())) + grow);
      const int y1 = std::min(kViewHeight, static_cast<int>(std::ceil(b[3].get<double>())) + grow);
      for (int y = y0; y < y1; ++y) {
        const std::size_t row = static_cast<std::size_t>(kViewWidth) * static_cast<std::size_t>(y);
        for (int x = x0; x < x1; ++x) scene[row + static_cast<std::size_t>(x)] = value;
      }
    };
    paint(boxes["canvas"], 0, 1);
    for (const auto& b : boxes["covers"]) paint(b, 6, 0);
    return scene;
  }

  /// The checks every viewer page passes; `prefix` names the screenshots. Returns the legend and
  /// the route the mouse click picked (its start is compared with voxnav by the caller).
  struct SeenPage {
    std::vector<FloorBand> legend;
    Image cut;  ///< the picture at the lower of the slider's two positions, where the floor shows most
    SceneMask scene;
    PageRoute picked;
  };
  SeenPage checkViewer(Page& page, const std::string& prefix, double cutHeight) {
    SeenPage seen;
    seen.legend = legendOf(page.evaluate("window.voxnav.legend"));
    const nlohmann::json firstFrame = page.evaluate("window.voxnav.firstFrameMs");
    EXPECT_TRUE(firstFrame.is_number() && firstFrame.get<double>() > 0.0) << "window.voxnav.firstFrameMs: " << firstFrame.dump();
    if (firstFrame.is_number()) {
      RecordProperty("first_frame_ms", std::to_string(firstFrame.get<double>()));
      std::cout << prefix << ": first frame " << firstFrame.get<double>() << " ms after navigation start (steps: "
                << page.evaluate("window.voxnav.timings").dump() << ")\n";
    }
    EXPECT_TRUE(page.evaluate("window.voxnav.lastPick == null").get<bool>()) << "a pick before any click";

    // 1. The first picture: not blank, and the floor's distance colours are on it.
    const SceneMask scene = sceneMask(page);
    seen.scene = scene;
    std::cout << prefix << ": the scene shows on " << 100.0 * static_cast<double>(std::count(scene.begin(), scene.end(), 1)) /
                                                            static_cast<double>(scene.size())
              << " % of the viewport (the rest under the page's panels)\n";
    const Image first = screenshot(page, prefix + "_1_initial");
    const PictureStats s = statsOf(first, seen.legend, scene);
    EXPECT_GE(s.distinctColours, 50u) << "a nearly blank picture";
    EXPECT_LE(s.commonestShare, 0.97) << "one colour covers almost the whole picture";
    EXPECT_GE(s.legendShare, 0.005) << "hardly any pixel has a legend colour: the floor's distance colours are not drawn";
    std::cout << prefix << ": " << s.distinctColours << " colours, the commonest on " << 100.0 * s.commonestShare
              << " %, legend colours on " << 100.0 * s.legendShare << " % of the pixels\n";

    // 2. The cut slider, moved as a person would (value + an input event): a new frame, another picture.
    const nlohmann::json slider = page.evaluate(
        "(() => { const c = document.getElementById('cut');"
        " return c ? {type: c.type, value: c.value, min: c.min, max: c.max} : null; })()");
    if (!slider.is_object() || slider["type"] != "range") throw CdpError("no <input type=range id=cut>: " + slider.dump());
    const std::string initialCut = slider["value"];
    // From the first view to a cut through the walls, or, when the first view already cuts near
    // that height, to the slider's top (nothing cut).
    const bool firstCutsThere = std::abs(std::stod(initialCut) - cutHeight) < 0.5;
    const std::string target = firstCutsThere ? slider["max"].get<std::string>() : std::to_string(cutHeight);
    long frames = page.evaluate("window.voxnav.frames").get<long>();
    const std::string cutValue = page.evaluate(
        "(() => { const c = document.getElementById('cut'); c.value = '" + target +
        "'; c.dispatchEvent(new Event('input', {bubbles: true})); return c.value; })()");
    frames = waitForFrame(page, frames);
    std::cout << prefix << ": the cut slider " << slider.dump() << " moved to " << cutValue << "\n";
    const Image cut = screenshot(page, prefix + "_2_cut");
    const double cutChange = differingShare(first, cut, scene);
    EXPECT_GE(cutChange, 0.01) << "moving the cut slider from " << initialCut << " to " << cutValue << " changed "
                               << 100.0 * cutChange << " % of the pixels";

    // 3. setCut() back to the first height gives the first picture again, and to the slider's value the cut one.
    page.evaluate("window.voxnav.setCut(" + initialCut + ")", true);
    const Image back = screenshot(page, prefix + "_3_setcut_back");
    const double backChange = differingShare(first, back, scene);
    EXPECT_LE(backChange, 0.002) << "setCut(" << initialCut << ") does not restore the first picture (" << 100.0 * backChange
                                 << " % differ)";
    page.evaluate("window.voxnav.setCut(" + cutValue + ")", true);
    const Image again = screenshot(page, prefix + "_4_setcut");
    const double againChange = differingShare(cut, again, scene);
    EXPECT_LE(againChange, 0.002) << "setCut(" << cutValue << ") and the slider at " << cutValue << " draw different pictures ("
                                  << 100.0 * againChange << " % differ)";
    EXPECT_EQ(page.evaluate("document.getElementById('cut').value").get<std::string>(), cutValue)
        << "setCut() does not move the slider";
    // The rest on the lower of the two cuts, where the walls are cut and the floor shows most.
    if (firstCutsThere) {
      page.evaluate("window.voxnav.setCut(" + initialCut + ")", true);
      seen.cut = back;
    } else {
      seen.cut = again;
    }

    // 4. A real click on a floor pixel picks the route from there.
    const FloorPixel at = findFloorPixel(seen.cut, seen.legend, 16, scene);
    if (at.x < 0) throw CdpError(prefix + ": no 9 x 9 patch of one legend colour (within 16) to click on");
    const FloorBand& band = seen.legend[static_cast<std::size_t>(at.band)];
    const Rgb clicked = seen.cut.at(at.x, at.y);
    std::cout << prefix << ": clicking (" << at.x << ", " << at.y << "), legend band " << band.from << "-" << band.to << " m\n";
    page.click(at.x, at.y);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    nlohmann::json pick;
    while ((pick = page.evaluate("window.voxnav.lastPick")).is_null() && std::chrono::steady_clock::now() < deadline) {
      chromium_->drainEvents(0.05);
    }
    seen.picked = pageRouteOf(pick, "window.voxnav.lastPick after a click on the floor");
    double farthest = 0.0;
    for (const auto& b : seen.legend) farthest = std::max(farthest, b.to);
    EXPECT_GE(seen.picked.distance, 0.0);
    EXPECT_LE(seen.picked.distance, farthest) << "beyond the legend's last band";
    // The clicked pixel's colour is the band of the floor under it; the pick snaps to a voxel nearby.
    std::ostringstream where;
    where << "the click landed on a pixel of colour (" << int{clicked.r} << ", " << int{clicked.g} << ", " << int{clicked.b}
          << "), nearest to the legend's (" << int{band.rgb.r} << ", " << int{band.rgb.g} << ", " << int{band.rgb.b} << ") of "
          << band.from << "-" << band.to << " m";
    EXPECT_GE(seen.picked.distance, band.from - 0.15) << where.str();
    EXPECT_LE(seen.picked.distance, band.to + 0.15) << where.str();
    const std::string info = page.evaluate("(document.getElementById('info') || {}).textContent || ''");
    const nlohmann::json shown = page.evaluate("[0, 1, 2, 3].map(d => window.voxnav.lastPick.distance_m.toFixed(d))");
    bool mentioned = false;
    for (const auto& t : shown) mentioned = mentioned || info.find(t.get<std::string>()) != std::string::npos;
    EXPECT_TRUE(mentioned) << "#info does not mention the distance " << seen.picked.distance << " m: \"" << info << "\"";
    // The picked route is drawn (a magenta tube, 0xff00c0) once the page has drawn its next frame.
    page.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))", true);
    const Image routed = screenshot(page, prefix + "_5_route");
    int magenta = 0;
    for (int y = 0; y < routed.height; ++y) {
      for (int x = 0; x < routed.width; ++x) {
        const Rgb c = routed.at(x, y);
        magenta += c.r > 200 && c.g < 90 && c.b > 140 && c.b < 240;
      }
    }
    EXPECT_GT(magenta, 20) << "no picked route (magenta) on the picture after the click";

    chromium_->drainEvents(0.05);
    EXPECT_TRUE(chromium_->consoleErrors().empty()) << chromium_->consoleErrorText();
    return seen;
  }

  /// `voxnav navigate MODEL EXITS -o nav`, then the page of nav/ into page/ (writeViewerPage).
  void navigateAndView(const std::string& model, const std::string& exits) {
    const CliRun nav = runCli("-q navigate " + model + exits + " -o " + file("nav"));
    ASSERT_EQ(nav.exitCode, 0) << nav.output;
    const CliRun view = writeViewerPage(file("nav"), file("page"));
    ASSERT_EQ(view.exitCode, 0) << view.output;
    ASSERT_TRUE(fs::exists(file("page/index.html"))) << view.output;
  }

  /// Every distance band that covers a good part of the floor (5 % of its columns, nav/distance.nrrd)
  /// shows in its colour on the cut picture: the floor is coloured by the field, not merely next to
  /// a legend that lists colours.
  void expectFloorBandsDrawn(const SeenPage& seen) {
    const std::vector<double> floorShare = floorShareByBand(file("nav/distance.nrrd"), seen.legend);
    const std::vector<double> pixelShare = pixelShareByBand(seen.cut, seen.legend, seen.scene);
    std::ostringstream missing;
    std::size_t large = 0, absent = 0;
    for (std::size_t k = 0; k < seen.legend.size(); ++k) {
      const FloorBand& b = seen.legend[k];
      std::cout << "band " << b.from << "-" << b.to << " m: " << 100.0 * floorShare[k] << " % of the floor, "
                << 100.0 * pixelShare[k] << " % of the scene's pixels\n";
      if (floorShare[k] < 0.05) continue;
      ++large;
      if (pixelShare[k] >= 0.001) continue;
      ++absent;
      missing << "\n  " << b.from << "-" << b.to << " m, rgb (" << int{b.rgb.r} << ", " << int{b.rgb.g} << ", " << int{b.rgb.b}
              << "): " << 100.0 * floorShare[k] << " % of the floor, " << 100.0 * pixelShare[k] << " % of the pixels";
    }
    EXPECT_EQ(absent, 0u) << absent << " of the " << large << " bands that cover 5 % of the floor or more are not drawn in their "
                          << "legend colour (within " << kLegendTolerance << " per channel; pictures in " << dir_.string() << "):"
                          << missing.str();
  }

  struct RouteStart {
    std::string name;
    std::array<double, 3> at;
  };
  /// routeFrom() on the page for each start, then the routes of `voxnav navigate MODEL EXITS --from
  /// ...` for the same starts and the clicked one (seen.picked, whose start is a standing point):
  /// the same field distance (1e-4 m), the same exit, and the page's polyline starts and ends where
  /// the descent of routes.csv does (1e-6 m: voxel centres on a 5 cm grid from 0 are exact in the
  /// file's 4 decimals). The page's polyline is the descent itself, not a smoothed line: each step
  /// goes to a neighbouring column (at most a voxel's diagonal across). Returns the page's routes,
  /// the clicked one last.
  std::vector<PageRoute> expectRoutesLikeNavigate(Page& page, const SeenPage& seen, std::vector<RouteStart> starts,
                                                  const std::string& model, const std::string& exits, double voxel) {
    std::vector<PageRoute> onPage;
    for (const RouteStart& s : starts) onPage.push_back(routeFromPage(page, s.at));
    starts.push_back({"the clicked route", seen.picked.points.front()});
    onPage.push_back(seen.picked);
    chromium_->drainEvents(0.05);
    EXPECT_TRUE(chromium_->consoleErrors().empty()) << chromium_->consoleErrorText();

    std::string from;
    for (const RouteStart& s : starts) {
      from += " --from " + std::to_string(s.at[0]) + "," + std::to_string(s.at[1]) + "," + std::to_string(s.at[2]);
    }
    const CliRun ref = runCli("--json navigate " + model + exits + from + " --no-pictures -o " + file("reference"), true);
    EXPECT_EQ(ref.exitCode, 0) << ref.output;
    if (ref.exitCode != 0) return onPage;
    const nlohmann::json summary = nlohmann::json::parse(ref.output);
    const std::map<int, RoutePoints> descents = descentsOfCsv(file("reference/routes.csv"));
    EXPECT_EQ(summary["routes"].size(), starts.size());
    for (std::size_t k = 0; k < starts.size() && k < summary["routes"].size(); ++k) {
      SCOPED_TRACE(starts[k].name);
      const nlohmann::json& r = summary["routes"][k];
      const PageRoute& mine = onPage[k];
      if (!r["reached"].get<bool>() || descents.count(static_cast<int>(k)) == 0) {
        ADD_FAILURE() << "voxnav navigate has no route from " << pointText(starts[k].at) << ": " << r.dump();
        continue;
      }
      const RoutePoints& written = descents.at(static_cast<int>(k));
      EXPECT_NEAR(mine.distance, r["field_distance_m"].get<double>(), 1e-4);
      EXPECT_EQ(mine.exit, summary["exits"][r["exit"].get<std::size_t>()]["name"].get<std::string>());
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(mine.points.front()[c], written.front()[c], 1e-6)
            << "start " << pointText(mine.points.front()) << " vs " << pointText(written.front());
        EXPECT_NEAR(mine.points.back()[c], written.back()[c], 1e-6)
            << "end " << pointText(mine.points.back()) << " vs " << pointText(written.back());
      }
      for (std::size_t i = 1; i < mine.points.size(); ++i) {
        const double across = std::hypot(mine.points[i][0] - mine.points[i - 1][0], mine.points[i][1] - mine.points[i - 1][1]);
        EXPECT_LE(across, voxel * std::sqrt(2.0) + 1e-6) << "step " << i << " jumps " << across << " m across: not the descent";
      }
      std::cout << starts[k].name << ": page " << mine.points.size() << " points, " << polylineLength(mine.points)
                << " m, field distance " << mine.distance << " m; voxnav " << written.size() << " points, "
                << r["length_m"].get<double>() << " m, " << r["field_distance_m"].get<double>() << " m\n";
    }
    return onPage;
  }

  std::string chromiumBinary_;
  fs::path dir_;
  std::unique_ptr<Chromium> chromium_;
};

// The client itself, on a page of its own: what the viewer tests rely on to fail. Every kind of page
// error is seen, console.log is not an error, a failing command names itself, and destroying the
// client leaves no Chromium process.
TEST_F(Browser, ClientSeesEveryKindOfPageErrorAndLeavesNoProcessBehind) {
  std::ofstream(file("errors.html")) << "<!DOCTYPE html><html><body><p>errors</p>\n"
                                        "<script>console.log('vx-log'); console.warn('vx-warn'); console.error('vx-error', 42);\n"
                                        "console.assert(1 === 2, 'vx-assert');</script>\n"
                                        "<script src=\"vx-missing.js\"></script>\n"
                                        "<script>throw new Error('vx-throw');</script>\n"
                                        "<script>window.vxDone = true;</script></body></html>\n";
  chromium_ = std::make_unique<Chromium>(chromiumBinary_, dir_.string(), 400, 300);
  Page page(*chromium_, chromium_->openPage());
  page.navigate("file://" + file("errors.html"));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!(page.evaluate("window.vxDone === true").get<bool>() && chromium_->consoleErrors().size() >= 4) &&
         std::chrono::steady_clock::now() < deadline) {
    chromium_->drainEvents(0.1);
  }
  chromium_->drainEvents(0.2);
  const std::string seen = chromium_->consoleErrorText();
  EXPECT_NE(seen.find("console.error: vx-error 42"), std::string::npos) << seen;
  EXPECT_NE(seen.find("console.assert: vx-assert"), std::string::npos) << seen;
  EXPECT_NE(seen.find("exception: Uncaught Error: vx-throw"), std::string::npos) << seen;
  EXPECT_NE(seen.find("vx-missing.js"), std::string::npos) << seen;
  EXPECT_EQ(seen.find("vx-log"), std::string::npos) << seen;
  EXPECT_EQ(seen.find("vx-warn"), std::string::npos) << seen;
  EXPECT_EQ(chromium_->consoleErrors().size(), 4u) << seen;

  try {
    (void)page.call("Voxnav.noSuchMethod");
    ADD_FAILURE() << "an unknown method did not throw";
  } catch (const CdpError& e) {
    EXPECT_NE(std::string(e.what()).find("Voxnav.noSuchMethod failed: "), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)page.evaluate("null.x"), CdpError);
  EXPECT_EQ(page.evaluate("Promise.resolve(6 * 7)", true), 42);

  const pid_t group = chromium_->pid();
  ASSERT_GT(group, 0);
  ASSERT_EQ(::kill(-group, 0), 0) << "Chromium's process group is not there while it runs";
  EXPECT_GE(processesMentioning(dir_.string()).size(), 3u) << "Chromium's processes do not name their profile";
  chromium_.reset();
  errno = 0;
  EXPECT_EQ(::kill(-group, 0), -1) << "a process of Chromium's group " << group << " is still there";
  EXPECT_EQ(errno, ESRCH);
  // Not even one outside the group (the crash handler runs in a session of its own).
  std::string left;
  for (const std::string& pid : processesMentioning(dir_.string())) left += " " + pid;
  EXPECT_TRUE(left.empty()) << "processes naming " << dir_.string() << " are still there:" << left;
  std::string zombies;
  for (const std::string& pid : zombieChildren()) zombies += " " + pid;
  EXPECT_TRUE(zombies.empty()) << "Chromium's processes ended but were not reaped:" << zombies;
}

TEST_F(Browser, TwoRoomsViewerDrawsCutsPicksAndRoutesLikeNavigate) {
  if (!voxnavHasView()) GTEST_SKIP() << "this build of voxnav has no `view` command";
  std::ofstream(file("rooms.boxes")) << kTwoRooms;
  ASSERT_EQ(runCli("-q build boxes " + file("rooms.boxes") + " -o " + file("rooms.nrrd")).exitCode, 0);
  const std::string exits = " --exit 6.0,1.6,0.1 --exit-name east";
  ASSERT_NO_FATAL_FAILURE(navigateAndView(file("rooms.nrrd"), exits));

  Page page = openViewer(file("page/index.html"));
  // A cut at 1 m takes the wall (0.1-2.6 m) down to under half its height.
  const SeenPage seen = checkViewer(page, "two_rooms", 1.0);
  expectFloorBandsDrawn(seen);
  // Starts on voxel centres (5 cm voxels from 0): one in the far (west) room, behind the door, and
  // one near the exit; and the clicked floor point.
  const std::vector<RouteStart> starts = {{"routeFrom in the west room", {1.025, 0.825, 0.1}},
                                          {"routeFrom near the exit", {4.525, 2.525, 0.1}}};
  const std::vector<PageRoute> onPage = expectRoutesLikeNavigate(page, seen, starts, file("rooms.nrrd"), exits, 0.05);
  // One storey: every point of every descent stands on the floor's top at 0.1 m.
  for (const PageRoute& r : onPage) {
    for (std::size_t i = 0; i < r.points.size(); ++i) EXPECT_NEAR(r.points[i][2], 0.1, 1e-6) << "point " << i;
  }
}

// The embedded apartment of `voxnav demo`, from the same box script (datasets/apartment): two
// storeys joined by stairs, furniture, one exit at the entrance. The demo itself writes no page and
// its folder (prefixed files) is not one `voxnav view` reads, so the model is built and navigated
// here as the demo does it.
TEST_F(Browser, ApartmentViewerDrawsCutsPicksAndRoutesDownTheStairs) {
  if (!voxnavHasView()) GTEST_SKIP() << "this build of voxnav has no `view` command";
  const std::string script = std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/apartment.boxes";
  ASSERT_EQ(runCli("-q build boxes " + script + " -o " + file("apartment.nrrd")).exitCode, 0);
  const std::string exits = " --exit 10.125,5.125,0.10 --exit-name entrance";
  ASSERT_NO_FATAL_FAILURE(navigateAndView(file("apartment.nrrd"), exits));

  Page page = openViewer(file("page/index.html"));
  // A cut at 1 m: the upper storey gone, the ground storey's walls at under half their height.
  const SeenPage seen = checkViewer(page, "apartment", 1.0);
  expectFloorBandsDrawn(seen);
  // Voxel centres: the living room upstairs (its route comes down the stairs) and the guest room.
  const std::vector<RouteStart> starts = {{"routeFrom in the living room upstairs", {5.025, 8.525, 2.5}},
                                          {"routeFrom in the guest room", {7.525, 7.525, 0.1}}};
  const std::vector<PageRoute> onPage = expectRoutesLikeNavigate(page, seen, starts, file("apartment.nrrd"), exits, 0.05);
  ASSERT_GE(onPage.size(), 1u);
  EXPECT_NEAR(onPage[0].points.front()[2], 2.5, 1e-6) << "the upstairs route does not start on the upper floor";
  EXPECT_NEAR(onPage[0].points.back()[2], 0.1, 1e-6) << "the upstairs route does not end on the ground floor";
}

}  // namespace
}  // namespace voxnav::test
