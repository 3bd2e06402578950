# owned by the io module
# NRRD grids (zlib), point clouds (PCL: only src/cloud_export.cpp includes it), meshes, atomic outputs.
voxnav_add_module(io
  SOURCES
    src/atomic_file.cpp
    src/cloud_export.cpp
    src/mesh_export.cpp
    src/nrrd.cpp
  PUBLIC_DEPS voxnav::core
  PRIVATE_DEPS ZLIB::ZLIB ${PCL_LIBRARIES})
# PCL's headers and definitions stay on this target, and only its TUs pay for them. SYSTEM keeps
# PCL's own warnings out of our warning-clean build.
target_include_directories(voxnav_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(voxnav_io PRIVATE ${PCL_DEFINITIONS})
