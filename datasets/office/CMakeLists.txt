# The office building's floor plans (README.md): the program that draws them, as a small library
# (used by `voxnav demo --dataset office` and the dataset test) and the `make_office_plans` tool.
# The PNGs and office.json beside this file are exactly what `make_office_plans datasets/office`
# writes (tests/builders/test_office_dataset.cpp checks it).
add_library(voxnav_office_dataset STATIC office_plans.cpp)
add_library(voxnav::office_dataset ALIAS voxnav_office_dataset)
target_include_directories(voxnav_office_dataset PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# It draws with OpenCV's core (cv::Mat rectangles); its files are written and read through io
# (PNG, text), like every file voxnav touches.
target_link_libraries(voxnav_office_dataset
  PUBLIC voxnav_sanitize
  PRIVATE opencv_core voxnav::io voxnav_warnings)

add_executable(make_office_plans make_office_plans.cpp)
target_link_libraries(make_office_plans PRIVATE voxnav_office_dataset voxnav_warnings voxnav_sanitize)
