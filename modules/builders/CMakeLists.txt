# voxnav::builders: models from box scripts and from floor plan images.
# OpenCV (image files, distance transforms) is used only by src/floorplan_image.cpp and
# src/wall_extraction.cpp; nlohmann_json by the two config readers. Both linked PRIVATE.
voxnav_add_module(builders
  SOURCES
    src/box_script.cpp
    src/floorplan.cpp
    src/floorplan_config.cpp
    src/floorplan_image.cpp
    src/wall_extraction.cpp
  PUBLIC_DEPS voxnav::core
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
