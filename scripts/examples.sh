#!/usr/bin/env bash
# The consumer projects in examples/, built against an installed voxnav:
#   1. `cmake --install BUILD_DIR` into a temporary prefix (headers, static libraries, voxnavConfig.cmake);
#   2. examples/consumer_tests: configured with -DCMAKE_PREFIX_PATH=<prefix>, built, its ctest run;
#   3. examples/scan_to_route: the same, then run on a scan made here: the box room
#      examples/scan_to_route/room.boxes built and scanned by the `voxnav` program of BUILD_DIR.
#
#   bash scripts/examples.sh [BUILD_DIR]     (default build/release, already built with its `voxnav`)
#
# Everything is written under a temporary directory, removed at the end (KEEP=1 keeps it).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
jobs=$(nproc 2>/dev/null || echo 2)
work=$(mktemp -d "${TMPDIR:-/tmp}/voxnav-examples.XXXXXX")
if [ "${KEEP:-0}" = 1 ]; then echo "examples: keeping $work"; else trap 'rm -rf "$work"' EXIT; fi
prefix=$work/prefix

echo "examples: installing $build into $prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null

launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
configure() {  # configure NAME
  cmake -S "examples/$1" -B "$work/$1" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
        "${launcher[@]}" >/dev/null
  cmake --build "$work/$1" -j "$jobs"
}

echo "examples: consumer_tests"
configure consumer_tests
ctest --test-dir "$work/consumer_tests" --output-on-failure

echo "examples: scan_to_route"
configure scan_to_route
voxnav=$build/apps/voxnav/voxnav
"$voxnav" build boxes examples/scan_to_route/room.boxes -o "$work/room.nrrd"
printf 'name,x,y,z\ncentre,2.1,1.6,1.5\n' > "$work/stations.csv"
"$voxnav" simulate "$work/room.nrrd" --stations "$work/stations.csv" --scanner demo -o "$work/scans" \
          --no-pictures --no-ply
"$work/scan_to_route/scan_to_route" "$work/scans/centre.pcd"
echo "examples: OK"
