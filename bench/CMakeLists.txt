# Google Benchmark programs (configured with -DVOXNAV_BUILD_BENCH=ON; the top level does
# find_package(benchmark)). Add a bench with one voxnav_add_bench() call below.

# voxnav_add_bench(NAME SOURCES ... DEPS ...): one benchmark executable linked with
# benchmark::benchmark_main unless a source defines main (then pass NO_MAIN).
function(voxnav_add_bench NAME)
  cmake_parse_arguments(ARG "NO_MAIN" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  if(ARG_NO_MAIN)
    target_link_libraries(${NAME} PRIVATE ${ARG_DEPS} benchmark::benchmark voxnav_warnings)
  else()
    target_link_libraries(${NAME} PRIVATE ${ARG_DEPS} benchmark::benchmark benchmark::benchmark_main voxnav_warnings)
  endif()
endfunction()

voxnav_add_bench(bench_nrrd SOURCES bench_nrrd.cpp DEPS voxnav::io)
voxnav_add_bench(bench_build SOURCES bench_build.cpp DEPS voxnav::builders voxnav::io)
target_compile_definitions(bench_build PRIVATE VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
voxnav_add_bench(bench_floorplan SOURCES bench_floorplan.cpp DEPS voxnav::builders voxnav::io)
target_compile_definitions(bench_floorplan PRIVATE VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
voxnav_add_bench(bench_render SOURCES bench_render.cpp DEPS voxnav::builders voxnav::io voxnav::render)
target_compile_definitions(bench_render PRIVATE VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Navigation: NavigableSpace against the direct convolution and against Recast (Debian's
# librecast-dev has no CMake config; without it the bench is skipped).
find_path(RECAST_INCLUDE_DIR Recast.h PATH_SUFFIXES recastnavigation)
find_library(RECAST_LIBRARY Recast)
if(RECAST_INCLUDE_DIR AND RECAST_LIBRARY)
  voxnav_add_bench(bench_navigation NO_MAIN
    SOURCES bench_navigation.cpp recast_walkable.cpp
    DEPS voxnav::navigation voxnav::builders voxnav::io)
  target_include_directories(bench_navigation SYSTEM PRIVATE ${RECAST_INCLUDE_DIR})
  target_link_libraries(bench_navigation PRIVATE ${RECAST_LIBRARY})
  target_compile_definitions(bench_navigation PRIVATE VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Models from BIM meshes: MeshVoxelizer + NavigableSpace against Recast on the duplex's triangles.
  voxnav_add_bench(bench_mesh NO_MAIN
    SOURCES bench_mesh.cpp recast_walkable.cpp
    DEPS voxnav::navigation voxnav::builders voxnav::io)
  target_include_directories(bench_mesh SYSTEM PRIVATE ${RECAST_INCLUDE_DIR})
  target_link_libraries(bench_mesh PRIVATE ${RECAST_LIBRARY})
  target_compile_definitions(bench_mesh PRIVATE VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "Recast (librecast-dev) not found: bench_navigation and bench_mesh are not built")
endif()
voxnav_add_bench(bench_distance SOURCES bench_distance.cpp DEPS voxnav::builders voxnav::io voxnav::navigation)
target_compile_definitions(bench_distance PRIVATE VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Scan simulation: MeshScene and VoxelScene against a bare Embree loop (bench_scan.cpp has its own
# main for the --no-report flag, and includes Embree for the baseline).
voxnav_add_bench(bench_scan NO_MAIN SOURCES bench_scan.cpp DEPS voxnav::simulation voxnav::builders voxnav::io)
target_link_libraries(bench_scan PRIVATE embree)
target_compile_definitions(bench_scan PRIVATE VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Carving: ThreeClassCarver against OctoMap (Debian's liboctomap-dev, a benchmark-only peer) on the
# apartment's seven simulated scans.
find_package(octomap QUIET)
if(octomap_FOUND)
  voxnav_add_bench(bench_carving NO_MAIN SOURCES bench_carving.cpp
    DEPS voxnav::carving voxnav::simulation voxnav::builders voxnav::io)
  target_include_directories(bench_carving SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(bench_carving PRIVATE ${OCTOMAP_LIBRARIES})
  target_compile_definitions(bench_carving PRIVATE VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "OctoMap (liboctomap-dev) not found: bench_carving is not built")
endif()
# The office navigation (datasets/office/ plans, 68.6 M voxels), both variants, step by step, with
# peak memory (bench_office.cpp has its own main for --report-only / --no-report).
voxnav_add_bench(bench_office NO_MAIN SOURCES bench_office.cpp DEPS voxnav::builders voxnav::io voxnav::navigation voxnav_office_dataset)
target_compile_definitions(bench_office PRIVATE VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Scanner-placement planning (issue 11): candidates, visibility, selection on the apartment.
voxnav_add_bench(bench_planning SOURCES bench_planning.cpp DEPS voxnav::planning voxnav::builders voxnav::io)
target_compile_definitions(bench_planning PRIVATE VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Scan files: io's PCD / PLY / E57 / PTX codecs against PCL's PCD and PLY readers and writers on a
# full-size organised scan (includes PCL, as the reference).
voxnav_add_bench(bench_scan_io NO_MAIN SOURCES bench_scan_io.cpp DEPS voxnav::io voxnav::sensor ${PCL_LIBRARIES})
target_include_directories(bench_scan_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_scan_io PRIVATE ${PCL_DEFINITIONS})
# The first frame of a `voxnav view` page in headless Chromium (issue 16), with the browser tests'
# DevTools client; skipped at run time without Chromium.
voxnav_add_bench(bench_view NO_MAIN SOURCES bench_view.cpp ../tests/browser/cdp_client.cpp DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(bench_view PRIVATE VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VOXNAV_EXE="$<TARGET_FILE:voxnav>")
add_dependencies(bench_view voxnav)
