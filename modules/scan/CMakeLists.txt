# The scan module: scanner model, ray scenes (an Embree triangle mesh, an exact voxel traversal)
# and the scan simulator of the paper's section 4. Embree is included by src/mesh_scene.cpp only.
voxnav_add_module(scan
  SOURCES
    src/scanner.cpp
    src/mesh_scene.cpp
    src/voxel_scene.cpp
    src/scan_simulator.cpp
    src/scan_cloud.cpp
  PUBLIC_DEPS voxnav::core
  PRIVATE_DEPS embree Threads::Threads)
