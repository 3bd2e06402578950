voxnav_add_test(test_planning
  SOURCES test_candidates.cpp test_visibility.cpp test_station_planner.cpp
  DEPS voxnav::planning voxnav::builders)
