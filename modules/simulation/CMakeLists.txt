# voxnav::simulation: ray scenes (an Embree triangle mesh, an exact voxel traversal) and the scan
# simulator of the paper's section 4. Embree is included by src/mesh_scene.cpp only and linked
# PRIVATE; only apps, benchmarks, tests (and scanner planning) depend on this module.
voxnav_add_module(simulation
  SOURCES
    src/mesh_scene.cpp
    src/voxel_scene.cpp
    src/scan_simulator.cpp
  PUBLIC_DEPS voxnav::core voxnav::sensor
  PRIVATE_DEPS embree Threads::Threads)
