# One gtest executable per module; each module's tests live in tests/<module>/.
# tests/browser drives Chromium, which is not instrumented: the sanitized build leaves it out
# (its tests are excluded from the debug-asan test preset anyway; docs/building.md).
set(_voxnav_test_dirs core sensor io builders render navigation simulation carving planning registration pipeline cli)
if(NOT VOXNAV_SANITIZE)
  list(APPEND _voxnav_test_dirs browser)
endif()
foreach(dir ${_voxnav_test_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The module graph: forbidden links (e.g. carving -> Embree) and heavy includes in public headers.
voxnav_add_module_graph_tests()
