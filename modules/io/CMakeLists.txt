# owned by the io module
# NRRD grids (zlib), point clouds and organised scans (PCL: only src/cloud_export.cpp and
# src/organised_cloud.cpp include it), meshes (assimp: only src/mesh_import.cpp), scanner stations,
# atomic outputs. io depends on sensor (Eigen-only value types: Station, Pose, ScanResult, ScanCloud).
voxnav_add_module(io
  SOURCES
    src/atomic_file.cpp
    src/cloud_export.cpp
    src/mesh_export.cpp
    src/mesh_import.cpp
    src/nrrd.cpp
    src/organised_cloud.cpp
    src/stations.cpp
    src/scan_file.cpp
    src/threedtk.cpp
    src/ptx.cpp
    src/e57.cpp
    src/e57_writer.cpp
    src/e57_xml.cpp
  PUBLIC_DEPS voxnav::core voxnav::sensor
  PRIVATE_DEPS ZLIB::ZLIB ${PCL_LIBRARIES} assimp::assimp)
# PCL's headers and definitions stay on this target, and only its TUs pay for them. SYSTEM keeps
# PCL's own warnings out of our warning-clean build.
target_include_directories(voxnav_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(voxnav_io PRIVATE ${PCL_DEFINITIONS})
