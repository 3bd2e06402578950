# One gtest executable per module; each module's tests live in tests/<module>/.
foreach(dir core sensor io builders render navigation simulation carving planning registration pipeline cli browser)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The module graph: forbidden links (e.g. carving -> Embree) and heavy includes in public headers.
voxnav_add_module_graph_tests()
