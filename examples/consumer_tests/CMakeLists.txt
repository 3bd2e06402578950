# A gtest suite of its own against the installed voxnav package.
#   cmake -S examples/consumer_tests -B build/consumer_tests -DCMAKE_PREFIX_PATH=<voxnav prefix>
#   cmake --build build/consumer_tests && ctest --test-dir build/consumer_tests
cmake_minimum_required(VERSION 3.22)
# C: voxnav's config finds PCL again, whose VTK looks for MPI::MPI_C.
project(voxnav_consumer_tests LANGUAGES C CXX)

find_package(voxnav 0.1 REQUIRED)
find_package(GTest REQUIRED)
include(GoogleTest)
enable_testing()

add_executable(consumer_tests test_installed_voxnav.cpp)
target_link_libraries(consumer_tests PRIVATE voxnav::navigation voxnav::carving GTest::gtest_main)
gtest_discover_tests(consumer_tests)
