voxnav_add_test(test_carving
  SOURCES test_three_class_carver.cpp test_carving_evaluation.cpp
  DEPS voxnav::carving voxnav::simulation)
