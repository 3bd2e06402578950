voxnav_add_test(test_builders
  SOURCES test_box_script.cpp test_apartment.cpp
  DEPS voxnav::builders)
