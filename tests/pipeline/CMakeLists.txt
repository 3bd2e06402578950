voxnav_add_test(test_pipeline
  SOURCES test_navigate.cpp test_floor_census.cpp test_panels.cpp test_carving_study.cpp test_scan_pictures.cpp
    test_station_evaluation.cpp
  DEPS voxnav::pipeline voxnav::simulation)
