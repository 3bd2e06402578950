# The carving module: scans (ScanCloud, from the sensor module) into three-class models, and their
# evaluation against a truth model. No heavy dependency of its own: the standard library and Eigen.
voxnav_add_module(carving
  SOURCES
    src/three_class_carver.cpp
    src/projection_carving.cpp
    src/carving_evaluation.cpp
    src/evidence_completion.cpp
  PUBLIC_DEPS voxnav::core voxnav::sensor
  PRIVATE_DEPS Threads::Threads)
