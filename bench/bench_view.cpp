/// \file bench_view.cpp
/// \brief The first frame of a `voxnav view` page in headless Chromium (SwiftShader WebGL), from
///        the page's navigation start to window.voxnav.firstFrameMs (the frame after the scene is
///        drawn), each repetition in a fresh browser:
///         - `BM_FirstFrame/running`: the browser is up first (a WebGL context on its blank page
///           waits for its GPU process), as when a user opens the page in a browser that runs;
///         - `BM_FirstFrame/launched_with_page`: the page is opened the moment the browser
///           answers, so the browser's own start-up (its GPU process) falls into the first frame.
///        Counters: the steps of window.voxnav.timings in ms after navigation start: scripts
///        parsed (scriptMs), WebGL renderer made (rendererMs), glTF parsed (sceneMs), the first
///        render() returned (drawCallMs); the time is when a pixel of that frame could be read back.
///
///        The page is the embedded apartment navigated as `voxnav demo` does (one exit at the
///        entrance, `voxnav view nav -o page`), or the index.html given with --page (e.g. the
///        demo's view/index.html or the office's).
///
/// Run: cmake --build build/release --target bench_view voxnav -j2 &&
///      build/release/bench/bench_view [--page DIR/index.html]
///      (5 repetitions; medians in the aggregates; skipped with a message without Chromium)

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include "../tests/browser/cdp_client.h"

namespace {

namespace fs = std::filesystem;
using voxnav::test::Chromium;
using voxnav::test::Page;

std::string g_page;  // the index.html measured
fs::path g_work;     // Chromium's profiles and the apartment's page

int run(const std::string& args) {
  const std::string command = std::string(VOXNAV_EXE) + " -q " + args;
  const int status = std::system(command.c_str());
  if (status != 0) std::cerr << "bench_view: `" << command << "` failed (" << status << ")\n";
  return status;
}

/// The apartment's page, as in Browser.ApartmentViewer*: built, navigated, viewed.
std::string apartmentPage() {
  const std::string dir = g_work.string();
  const std::string script = std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/apartment.boxes";
  if (run("build boxes " + script + " -o " + dir + "/apartment.nrrd") != 0) return "";
  if (run("navigate " + dir + "/apartment.nrrd --exit 10.125,5.125,0.10 --exit-name entrance --no-pictures -o " + dir + "/nav") != 0) {
    return "";
  }
  if (run("view " + dir + "/nav -o " + dir + "/page") != 0) return "";
  return dir + "/page/index.html";
}

void firstFrame(benchmark::State& state, bool browserRunning) {
  const std::string binary = voxnav::test::findChromium();
  if (binary.empty()) {
    state.SkipWithError("Chromium is not installed (apt install chromium, or set CHROMIUM)");
    return;
  }
  for (auto _ : state) {
    const fs::path profile = g_work / ("chromium-" + std::to_string(state.iterations()));
    fs::remove_all(profile);
    fs::create_directories(profile);
    try {
      Chromium chromium(binary, profile.string(), 1280, 800);
      Page page(chromium, chromium.openPage());
      page.setViewport(1280, 800);
      if (browserRunning) page.waitForWebGl();
      page.navigate("file://" + fs::absolute(g_page).string());
      page.waitForViewer(60.0);
      const nlohmann::json t = page.evaluate("({first: window.voxnav.firstFrameMs, steps: window.voxnav.timings})");
      state.SetIterationTime(t["first"].get<double>() / 1000.0);
      for (const char* step : {"scriptMs", "rendererMs", "sceneMs", "drawCallMs"}) {
        if (t["steps"].contains(step)) state.counters[step] = t["steps"][step].get<double>();
      }
    } catch (const voxnav::test::CdpError& e) {
      state.SkipWithError(e.what());
      break;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::vector<std::string> rest(argv + 1, argv + argc);
  for (std::size_t i = 0; i < rest.size(); ++i) {
    if (rest[i] == "--page" && i + 1 < rest.size()) g_page = rest[++i];
    else {
      std::cerr << "bench_view: unknown argument " << rest[i] << " (--page INDEX_HTML)\n";
      return 2;
    }
  }
  g_work = fs::temp_directory_path() / ("voxnav_bench_view_" + std::to_string(::getpid()));
  fs::create_directories(g_work);
  if (g_page.empty()) g_page = apartmentPage();
  if (g_page.empty() || !fs::exists(g_page)) {
    std::cerr << "bench_view: no page to measure (" << g_page << ")\n";
    fs::remove_all(g_work);
    return 1;
  }
  std::cout << "page: " << g_page << "\n";
  for (const auto& [name, running] : {std::pair{"BM_FirstFrame/running", true}, std::pair{"BM_FirstFrame/launched_with_page", false}}) {
    const bool r = running;
    benchmark::RegisterBenchmark(name, [r](benchmark::State& s) { firstFrame(s, r); })
        ->UseManualTime()
        ->Iterations(1)
        ->Repetitions(5)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  fs::remove_all(g_work, ec);
  return 0;
}
