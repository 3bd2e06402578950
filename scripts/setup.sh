#!/usr/bin/env bash
# voxnav set-up on Debian 12: installs the Debian packages that are missing, builds, and runs.
#
#   bash scripts/setup.sh demo    install + Release build of the `voxnav` program only + `voxnav demo` into out/demo
#   bash scripts/setup.sh test    install + Release build (library, program, tests) + every test (ctest)
#   bash scripts/setup.sh asan    install + Debug build with ASan/UBSan (library, program, tests) + every test
#   bash scripts/setup.sh bench   install + Release build with the benchmarks (bench/) + the benchmarks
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
  liboctomap-dev librecast-dev
)

install_deps() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#PACKAGES[@]} Debian packages are installed"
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

cmd=${1:-demo}
case "$cmd" in
  deps) install_deps ;;
  demo)
    install_deps
    build release demo
    ./build/release/apps/voxnav/voxnav demo -o out/demo
    ;;
  test)
    install_deps
    build release
    ctest --preset release -j "$(jobs)"
    ;;
  asan)
    install_deps
    build debug-asan
    ctest --preset debug-asan -j "$(jobs)"
    ;;
  bench)
    install_deps
    build bench
    for b in build/release/bench/bench_*; do [ -x "$b" ] && "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true; done
    ;;
  *) echo "usage: $0 {demo|test|asan|bench|deps}" >&2; exit 2 ;;
esac
