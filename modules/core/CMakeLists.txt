voxnav_add_module(core
  SOURCES
    src/column_runs.cpp
    src/errors.cpp
    src/format.cpp
    src/grid_geometry.cpp
    src/grid_operator.cpp
    src/image.cpp
    src/memory.cpp
    src/merged_surface.cpp
    src/point_set.cpp
    src/progress.cpp
    src/voxel_class.cpp
    src/voxel_surface.cpp
  PUBLIC_DEPS Eigen3::Eigen Threads::Threads)
