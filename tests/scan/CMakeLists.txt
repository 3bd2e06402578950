voxnav_add_test(test_scan
  SOURCES
    test_scanner.cpp
    test_voxel_scene.cpp
    test_mesh_scene.cpp
    test_scene_agreement.cpp
    test_scan_simulator.cpp
  DEPS voxnav::scan)
