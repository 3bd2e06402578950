# voxnav_add_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Defines the static library voxnav_<NAME> with the alias voxnav::<NAME>; public headers live in
# modules/<NAME>/include/voxnav/<NAME>/ and are included as <voxnav/<NAME>/file.h>.
# The module is also installed and exported: `cmake --install` puts its headers under include/,
# the library under lib/, and the target as voxnav::<NAME> into the voxnav package (VoxnavInstall.cmake).
# A static library's PRIVATE dependencies reach its consumers as $<LINK_ONLY:...>, so they must be
# targets the package config finds again (cmake/voxnavConfig.cmake.in) or plain library files;
# voxnav_warnings stays in the build, voxnav_sanitize is exported (empty unless VOXNAV_SANITIZE).
# Every module is registered in the global property VOXNAV_MODULES, which the module graph check
# (VoxnavGraph.cmake) walks.
function(voxnav_add_module NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(voxnav_${NAME} STATIC ${ARG_SOURCES})
  if(VOXNAV_UNITY)
    set_target_properties(voxnav_${NAME} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${VOXNAV_UNITY_BATCH})
  endif()
  add_library(voxnav::${NAME} ALIAS voxnav_${NAME})
  set_target_properties(voxnav_${NAME} PROPERTIES EXPORT_NAME ${NAME})
  target_compile_features(voxnav_${NAME} PUBLIC cxx_std_17)  # the headers need C++17, consumers too
  target_include_directories(voxnav_${NAME} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(voxnav_${NAME}
    PUBLIC ${ARG_PUBLIC_DEPS} voxnav_sanitize
    PRIVATE ${ARG_PRIVATE_DEPS})
  # The warnings as this target's own options, not as a link to voxnav_warnings: a static
  # library's PRIVATE links are exported ($<LINK_ONLY:>), and consumers must not get our warnings.
  target_compile_options(voxnav_${NAME} PRIVATE $<TARGET_PROPERTY:voxnav_warnings,INTERFACE_COMPILE_OPTIONS>)
  install(TARGETS voxnav_${NAME} EXPORT voxnavTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
  set_property(GLOBAL APPEND PROPERTY VOXNAV_MODULES ${NAME})
endfunction()

# voxnav_add_test(NAME SOURCES ... DEPS ...): one gtest executable, every case registered with ctest.
function(voxnav_add_test NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  if(VOXNAV_UNITY)
    set_target_properties(${NAME} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${VOXNAV_UNITY_BATCH})
    # A fixture in an anonymous namespace, included into a batch, is "not in the main file" to GCC.
    target_compile_options(${NAME} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
  endif()
  target_link_libraries(${NAME} PRIVATE ${ARG_DEPS} GTest::gtest_main voxnav_warnings voxnav_sanitize)
  target_compile_definitions(${NAME} PRIVATE
    VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${NAME} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "VOXNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()
