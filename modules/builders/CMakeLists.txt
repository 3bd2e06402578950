# voxnav::builders: models from box scripts, floor plan images and triangle meshes.
# builders take decoded inputs (texts, images) and reader callbacks for the files they name
# (readers.h); io supplies the file-backed readers. OpenCV (distance transforms, no codecs) is used
# only by src/wall_extraction.cpp; nlohmann_json by the two config parsers. Both linked PRIVATE.
voxnav_add_module(builders
  SOURCES
    src/box_script.cpp
    src/floorplan.cpp
    src/floorplan_config.cpp
    src/wall_extraction.cpp
    src/mesh_voxelizer.cpp
    src/bim_elements.cpp
  PUBLIC_DEPS voxnav::core
  PRIVATE_DEPS opencv_core opencv_imgproc nlohmann_json::nlohmann_json)
