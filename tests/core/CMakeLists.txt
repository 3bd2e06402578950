voxnav_add_test(test_core
  SOURCES test_grid_geometry.cpp test_dense_grid.cpp test_memory.cpp test_operator.cpp test_point_set.cpp test_voxel_surface.cpp test_merged_surface.cpp test_parallel.cpp test_format.cpp test_image.cpp
  DEPS voxnav::core)
