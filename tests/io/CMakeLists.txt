voxnav_add_test(test_io
  SOURCES test_atomic_file.cpp test_nrrd.cpp test_cloud_export.cpp test_mesh_export.cpp test_mesh_import.cpp test_stations.cpp
    test_organised_cloud.cpp
    test_e57.cpp test_threedtk.cpp test_ptx.cpp test_scan_file.cpp
  DEPS voxnav::io voxnav::simulation)  # room_scan.h simulates the scans it writes
