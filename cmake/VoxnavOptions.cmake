# Compiler warnings and sanitizers as INTERFACE targets, linked by every voxnav target.
add_library(voxnav_warnings INTERFACE)
add_library(voxnav::warnings ALIAS voxnav_warnings)
target_compile_options(voxnav_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)

add_library(voxnav_sanitize INTERFACE)
if(VOXNAV_SANITIZE)
  target_compile_options(voxnav_sanitize INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(voxnav_sanitize INTERFACE -fsanitize=address,undefined)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
