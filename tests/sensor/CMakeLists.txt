voxnav_add_test(test_sensor
  SOURCES test_scanner.cpp test_scan_result.cpp test_organised_lattice.cpp
  DEPS voxnav::sensor)
