voxnav_add_test(test_simulation
  SOURCES
    test_voxel_scene.cpp
    test_mesh_scene.cpp
    test_scene_agreement.cpp
    test_scan_simulator.cpp
  DEPS voxnav::simulation)
