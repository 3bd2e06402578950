# A program built on the installed voxnav package: scans in, navigable floor and distances out.
#   cmake -S examples/scan_to_route -B build/scan_to_route -DCMAKE_PREFIX_PATH=<voxnav prefix>
cmake_minimum_required(VERSION 3.22)
# C: voxnav's config finds PCL again, whose VTK looks for MPI::MPI_C.
project(voxnav_scan_to_route LANGUAGES C CXX)

find_package(voxnav 0.1 REQUIRED)

add_executable(scan_to_route main.cpp)
target_link_libraries(scan_to_route PRIVATE voxnav::io voxnav::carving voxnav::navigation)
