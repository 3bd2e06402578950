# voxnav_add_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Defines the static library voxnav_<NAME> with the alias voxnav::<NAME>; public headers live in
# modules/<NAME>/include/voxnav/<NAME>/ and are included as <voxnav/<NAME>/file.h>.
function(voxnav_add_module NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(voxnav_${NAME} STATIC ${ARG_SOURCES})
  add_library(voxnav::${NAME} ALIAS voxnav_${NAME})
  target_include_directories(voxnav_${NAME} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(voxnav_${NAME}
    PUBLIC ${ARG_PUBLIC_DEPS} voxnav_sanitize
    PRIVATE ${ARG_PRIVATE_DEPS} voxnav_warnings)
endfunction()

# voxnav_add_test(NAME SOURCES ... DEPS ...): one gtest executable, every case registered with ctest.
function(voxnav_add_test NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  target_link_libraries(${NAME} PRIVATE ${ARG_DEPS} GTest::gtest_main voxnav_warnings voxnav_sanitize)
  target_compile_definitions(${NAME} PRIVATE
    VOXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${NAME} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "VOXNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()
