cmake_minimum_required(VERSION 3.22)
# C is enabled only because VTK (pulled in by PCL's io) looks for MPI::MPI_C.
project(voxnav VERSION 0.1.0 LANGUAGES C CXX)

# voxnav: navigation in indoor voxel models.
# Modules are static libraries (voxnav::core, voxnav::io, ...) built from explicit source lists;
# the heavy dependencies (PCL, Embree, OpenCV, assimp) are linked PRIVATE by the modules that wrap
# them, so only those few translation units pay their compile cost. IFC++ (the IFC reader) too.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VOXNAV_BUILD_TESTS "Build the gtest suites" ON)
option(VOXNAV_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(VOXNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The libFuzzer harnesses of tests/fuzz/ (clang only; preset `fuzz`, docs/fuzzing.md).
option(VOXNAV_FUZZ "Build the libFuzzer harnesses (clang, -fsanitize=fuzzer,address,undefined)" OFF)
# Unity batches: each library's and test executable's sources compiled a few to a translation
# unit, so that Eigen, gtest and our headers are parsed once a batch (CI builds twice from
# scratch). Off for file-by-file builds while editing one file of a large batch.
option(VOXNAV_UNITY "Compile modules and tests in unity batches" ON)
set(VOXNAV_UNITY_BATCH 4 CACHE STRING "Sources per unity batch")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(VoxnavOptions)
include(VoxnavModule)
include(VoxnavFuzz)     # VOXNAV_FUZZ: clang's fuzzer instrumentation and sanitizers on every target
include(VoxnavGraph)    # the module graph check (ctest ModuleGraph.*)
include(VoxnavInstall)  # cmake --install: headers, static libraries, voxnavConfig.cmake

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters kdtree search registration sample_consensus segmentation)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
# IFC++ (Debian's libifcplusplus-dev: IFC2X3 and IFC4 files, geometry by carve) has no CMake
# config; its libraries live in a private directory (the /usr/lib symlinks are not guaranteed), found
# there first. The full paths are linked PRIVATE by io, so CMake's build RPATH lets the executables
# find them at run time. Nothing installs an executable, so no INSTALL_RPATH is needed.
find_path(IFCPP_INCLUDE_DIR ifcpp/model/BuildingModel.h)
find_library(IFCPP_LIBRARY IfcPlusPlus PATHS /usr/lib/ifcplusplus NO_DEFAULT_PATH)
find_library(IFCPP_LIBRARY IfcPlusPlus)
find_library(IFCPP_CARVE_LIBRARY carve PATHS /usr/lib/ifcplusplus NO_DEFAULT_PATH)
find_library(IFCPP_CARVE_LIBRARY carve)
if(NOT IFCPP_INCLUDE_DIR OR NOT IFCPP_LIBRARY OR NOT IFCPP_CARVE_LIBRARY)
  message(FATAL_ERROR "IFC++ not found (apt-get install libifcplusplus-dev, scripts/setup.sh)")
endif()

add_subdirectory(modules/core)
add_subdirectory(modules/sensor)
add_subdirectory(modules/io)
add_subdirectory(modules/builders)
add_subdirectory(modules/render)
add_subdirectory(modules/navigation)
add_subdirectory(modules/simulation)
add_subdirectory(modules/carving)
add_subdirectory(modules/planning)
if(EXISTS ${PROJECT_SOURCE_DIR}/modules/registration/CMakeLists.txt)
  add_subdirectory(modules/registration)
endif()
add_subdirectory(modules/pipeline)
add_subdirectory(apps/voxnav)

if(VOXNAV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
# The fuzz harnesses (VOXNAV_FUZZ) and, in the normal test suite, their corpora replayed.
if(VOXNAV_BUILD_TESTS OR VOXNAV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(VOXNAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()
