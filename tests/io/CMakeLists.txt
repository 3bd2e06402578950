voxnav_add_test(test_io
  SOURCES test_atomic_file.cpp test_nrrd.cpp test_cloud_export.cpp test_mesh_export.cpp test_mesh_import.cpp test_stations.cpp
    test_organised_cloud.cpp test_scan_codecs.cpp test_scan_codecs_pcl.cpp
    test_e57.cpp test_threedtk.cpp test_ptx.cpp test_scan_file.cpp
    test_image_file.cpp test_text_file.cpp test_routes_file.cpp test_mesh_import_fbx.cpp test_ifc_import.cpp
    test_hostile_inputs.cpp test_gltf.cpp
  DEPS voxnav::io opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json ${PCL_LIBRARIES} assimp::assimp)
# test_image_file.cpp reads and writes a few files with OpenCV directly, to check io's codecs
# against an independent decoder.
# test_scan_codecs_pcl.cpp checks io's PCD and PLY codecs against PCL's own reader and writers
# (the independent reference); it is the one test TU that includes PCL, kept out of the unity
# batches so that only it pays PCL's compile time.
target_include_directories(test_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(test_io PRIVATE ${PCL_DEFINITIONS})
set_source_files_properties(test_scan_codecs_pcl.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# test_mesh_import_fbx.cpp writes an FBX with assimp's own exporter (the independent writer).
