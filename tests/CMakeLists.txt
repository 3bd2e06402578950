# One gtest executable per module; each module's tests live in tests/<module>/.
foreach(dir core io builders render navigation scan carving registration cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
