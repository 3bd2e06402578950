# owned by the io module
# NRRD grids (zlib), point clouds and organised scans (our own PCD and PLY codecs; PCL only for
# its LZF codec in src/pcd_file.cpp), meshes (assimp: only src/mesh_import.cpp), scanner stations,
# images and range images (OpenCV codecs: only src/image_file.cpp, through the plugin of
# plugin/image_codecs.cpp), text files, route GeoJSON/CSV (nlohmann_json: only
# src/routes_file.cpp), IFC models per element (IFC++ and carve: only src/ifc_import.cpp), atomic
# outputs. Every file voxnav reads or writes goes through this module, every output through its
# atomic writer. io depends on sensor (Eigen-only value types: Station, Pose, ScanResult, ScanCloud).
voxnav_add_module(io
  SOURCES
    src/atomic_file.cpp
    src/cloud_export.cpp
    src/mesh_export.cpp
    src/mesh_import.cpp
    src/ifc_import.cpp
    src/nrrd.cpp
    src/organised_cloud.cpp
    src/file_bytes.cpp
    src/pcd_file.cpp
    src/ply_file.cpp
    src/stations.cpp
    src/scan_file.cpp
    src/threedtk.cpp
    src/ptx.cpp
    src/e57.cpp
    src/e57_writer.cpp
    src/e57_xml.cpp
    src/image_file.cpp
    src/text_file.cpp
    src/routes_file.cpp
    src/gltf.cpp
  PUBLIC_DEPS voxnav::core voxnav::sensor
  PRIVATE_DEPS ZLIB::ZLIB ${PCL_LIBRARIES} assimp::assimp opencv_core opencv_imgproc
    nlohmann_json::nlohmann_json ${IFCPP_LIBRARY} ${IFCPP_CARVE_LIBRARY} ${CMAKE_DL_LIBS})
# OpenCV's imread / imwrite live in a plugin that image_file.cpp loads on first use
# (plugin/image_codecs.cpp: libopencv_imgcodecs brings GDAL and ~110 libraries, which cost every
# process start 0.15 s when linked). Built with io, found by image_file.cpp in the build tree or
# where it is installed.
add_library(voxnav_image_codecs MODULE plugin/image_codecs.cpp)
target_link_libraries(voxnav_image_codecs PRIVATE opencv_core opencv_imgcodecs voxnav_sanitize)
target_compile_options(voxnav_image_codecs PRIVATE $<TARGET_PROPERTY:voxnav_warnings,INTERFACE_COMPILE_OPTIONS>)
set_target_properties(voxnav_image_codecs PROPERTIES CXX_VISIBILITY_PRESET hidden)
add_dependencies(voxnav_io voxnav_image_codecs)
target_compile_definitions(voxnav_io PRIVATE
  VOXNAV_IMAGE_CODECS_FILE="$<TARGET_FILE_NAME:voxnav_image_codecs>"
  VOXNAV_IMAGE_CODECS_BUILD_DIR="$<TARGET_FILE_DIR:voxnav_image_codecs>"
  VOXNAV_IMAGE_CODECS_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/voxnav")
install(TARGETS voxnav_image_codecs LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/voxnav)
# PCL's headers and definitions stay on this target, and only its TUs pay for them. SYSTEM keeps
# PCL's own warnings out of our warning-clean build.
target_include_directories(voxnav_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(voxnav_io PRIVATE ${PCL_DEFINITIONS})
# IFC++'s headers (and carve's, which they include) are heavy and define macros and global
# typedefs (vec3, shared_ptr in the global namespace): ifc_import.cpp is compiled on its own.
target_include_directories(voxnav_io SYSTEM PRIVATE ${IFCPP_INCLUDE_DIR})
set_source_files_properties(src/ifc_import.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
