voxnav_add_test(test_io
  SOURCES test_atomic_file.cpp test_nrrd.cpp test_cloud_export.cpp test_mesh_export.cpp test_mesh_import.cpp test_stations.cpp
    test_organised_cloud.cpp
    test_e57.cpp test_threedtk.cpp test_ptx.cpp test_scan_file.cpp
    test_image_file.cpp test_text_file.cpp test_routes_file.cpp
  DEPS voxnav::io opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
# test_image_file.cpp reads and writes a few files with OpenCV directly, to check io's codecs
# against an independent decoder.
