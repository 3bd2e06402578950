voxnav_add_module(navigation
  SOURCES
    src/actor.cpp
    src/connected_components.cpp
    src/distance_field.cpp
    src/label_grids.cpp
    src/navigable_space.cpp
    src/routes.cpp
  PUBLIC_DEPS voxnav::core)
