#!/usr/bin/env bash
# voxnav set-up on Debian 12: installs the Debian packages that are missing, builds, and runs.
#
#   bash scripts/setup.sh demo    install + Release build of the `voxnav` program only + `voxnav demo` into out/demo
#   bash scripts/setup.sh test    install (+ chromium for tests/browser) + Release build (library, program, tests) + every test (ctest)
#   bash scripts/setup.sh asan    install + Debug build with ASan/UBSan (library, program, tests) + every test
#   bash scripts/setup.sh bench   install + Release build with the benchmarks (bench/) + the benchmarks
#   bash scripts/setup.sh fuzz    install + the libFuzzer harnesses (clang, preset fuzz) + each run for
#                                 VOXNAV_FUZZ_SECONDS (default 15) on its corpus; fails on any finding
#   bash scripts/setup.sh deps    only the packages
#
# Each command builds only what it runs: `demo` neither tests nor benchmarks, `test`/`asan` no
# benchmarks (presets release and debug-asan), `bench` turns them on (preset bench, same build dir).
# Idempotent: packages already installed are not touched, builds are incremental.
# Needs root (or sudo) only when something is missing. Nothing is downloaded but Debian packages.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  cmake ninja-build g++ ccache pkg-config
  libeigen3-dev zlib1g-dev
  libpcl-dev libembree-dev libopencv-dev libassimp-dev libifcplusplus-dev
  libcli11-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  clang libclang-rt-14-dev lld
  liboctomap-dev librecast-dev
  libjs-three
)
# Only for the test suite: the page of `voxnav view` opened in a real browser (tests/browser).
TEST_PACKAGES=(chromium)
# Only for the benchmarks: Open3D's volumetric integration, the peer of bench/open3d_integration.py.
BENCH_PACKAGES=(python3-open3d)

install_deps() {
  local missing=() wanted=("${PACKAGES[@]}")
  [ "${1:-}" = "test" ] && wanted+=("${TEST_PACKAGES[@]}")
  [ "${1:-}" = "bench" ] && wanted+=("${BENCH_PACKAGES[@]}")
  for p in "${wanted[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#wanted[@]} Debian packages are installed"
    return
  fi
  echo "setup: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

jobs() { nproc 2>/dev/null || echo 2; }

build() {  # build CONFIGURE_PRESET [BUILD_PRESET]
  cmake --preset "$1" >/dev/null
  cmake --build --preset "${2:-$1}" -j "$(jobs)"
}

# run_fuzzer NAME SECONDS: one harness of tests/fuzz/ on a scratch copy of its seeds and regressions
# (new inputs go to build/fuzz/fuzz-work/NAME/corpus, never into the committed corpus), with its
# dictionary. libFuzzer exits non-zero on a crash, a sanitizer report, a leak, an input slower than
# -timeout or an RSS above -rss_limit_mb; the reproducer lands in fuzz-work/NAME/ (docs/fuzzing.md).
run_fuzzer() {
  local name=$1 seconds=$2 dict=""
  local work=build/fuzz/fuzz-work/$name
  rm -rf "$work" && mkdir -p "$work/corpus"
  case "$name" in
    box_script|nrrd|pcd|ply|e57|threedtk|stations) dict=tests/fuzz/dict/$name.dict ;;
    floorplan_config|mlstruct|routes) dict=tests/fuzz/dict/json.dict ;;
  esac
  local dirs=("$work/corpus" "tests/fuzz/corpus/$name")
  [ -d "tests/fuzz/regressions/$name" ] && dirs+=("tests/fuzz/regressions/$name")
  if timeout $((seconds + 120)) "build/fuzz/tests/fuzz/fuzz_$name" -max_total_time="$seconds" -timeout=10 \
       -rss_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$work/" ${dict:+-dict=$dict} "${dirs[@]}" \
       >"$work/log" 2>&1; then
    echo "fuzz: $name ok ($(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log" | grep -o '[0-9]*$') runs," \
      "$(grep -o 'cov: [0-9]* ft: [0-9]*' "$work/log" | tail -1))"
  else
    echo "fuzz: $name FAILED (log and reproducer in $work):" >&2
    grep -E "^==[0-9]+==ERROR|runtime error|what\(\)|SUMMARY|Test unit written" "$work/log" | head -12 >&2
    return 1
  fi
}

fuzz_all() {  # every harness, $(jobs) at a time
  local seconds=${VOXNAV_FUZZ_SECONDS:-15} failed=0 pids=() name
  for name in box_script nrrd pcd ply e57 ptx threedtk stations floorplan_config mlstruct routes; do
    run_fuzzer "$name" "$seconds" &
    pids+=($!)
    if [ ${#pids[@]} -ge "$(jobs)" ]; then
      wait "${pids[0]}" || failed=1
      pids=("${pids[@]:1}")
    fi
  done
  for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
  return $failed
}

cmd=${1:-demo}
case "$cmd" in
  deps) install_deps ;;
  demo)
    install_deps
    build release demo
    ./build/release/apps/voxnav/voxnav demo -o out/demo
    ;;
  test)
    install_deps test
    build release
    ctest --preset release -j "$(jobs)"
    ;;
  asan)
    install_deps
    build debug-asan
    ctest --preset debug-asan -j "$(jobs)"
    ;;
  bench)
    install_deps bench
    build bench
    for b in build/release/bench/bench_*; do [ -x "$b" ] && "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true; done
    # Open3D's integration on the apartment's seven terrestrial scans (docs/benchmarks.md).
    v=build/release/apps/voxnav/voxnav scans=build/release/bench/terrestrial
    if [ ! -f "$scans/ground_hall.pcd" ]; then
      mkdir -p "$scans"
      "$v" build boxes datasets/apartment/apartment.boxes -o "$scans/apartment.nrrd"
      "$v" simulate "$scans/apartment.nrrd" --stations datasets/apartment/stations.csv --no-pictures -o "$scans"
    fi
    /usr/bin/python3 bench/open3d_integration.py "$scans"/*.pcd
    ;;
  fuzz)
    install_deps
    build fuzz
    fuzz_all
    ;;
  *) echo "usage: $0 {demo|test|asan|bench|fuzz|deps}" >&2; exit 2 ;;
esac
