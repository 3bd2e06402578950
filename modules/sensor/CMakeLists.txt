# voxnav::sensor: what a laser scanner is and what it records, as plain values on Eigen alone:
# Pose, ScannerModel (beam angles), Station, RangeImage, ScanResult, ScanCloud, and the pure
# conversions between them. io, render, carving and registration depend on this and nothing heavier.
voxnav_add_module(sensor
  SOURCES
    src/scanner.cpp
    src/scan_cloud.cpp
    src/scan_result.cpp
    src/scan_sampling.cpp
  PUBLIC_DEPS voxnav::core)
