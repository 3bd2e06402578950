voxnav_add_test(test_sensor
  SOURCES test_scanner.cpp
  DEPS voxnav::sensor)
