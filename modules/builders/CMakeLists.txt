voxnav_add_module(builders
  SOURCES
    src/box_script.cpp
  PUBLIC_DEPS voxnav::core)
