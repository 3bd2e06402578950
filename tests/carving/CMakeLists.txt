voxnav_add_test(test_carving
  SOURCES test_three_class_carver.cpp test_carving_evaluation.cpp test_evidence_completion.cpp test_projection_carving.cpp
  DEPS voxnav::carving voxnav::simulation voxnav::builders voxnav::io)
