# The fuzz build (option VOXNAV_FUZZ, preset `fuzz`, docs/fuzzing.md): every target compiled by
# clang with libFuzzer's coverage instrumentation and ASan + UBSan (-fsanitize=fuzzer-no-link,...),
# the harness programs of tests/fuzz/ linked with -fsanitize=fuzzer (its main). UBSan does not
# recover, so undefined behaviour (a double-to-int overflow, a misaligned load) is a crash that
# libFuzzer reports with its input. Included before the modules, so the flags reach every target.
if(VOXNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VOXNAV_FUZZ needs clang (libFuzzer): cmake --preset fuzz, docs/fuzzing.md")
  endif()
  if(VOXNAV_SANITIZE)
    message(FATAL_ERROR "VOXNAV_FUZZ sets its own sanitizers; leave VOXNAV_SANITIZE off")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # lld (Debian `lld`) links the ASan program against PCL's and VTK's many libraries in a few
  # seconds where GNU ld takes tens.
  find_program(VOXNAV_LLD ld.lld)
  if(VOXNAV_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

# voxnav_fuzz_subset(NAME MODULE EXCLUDE_REGEX): a static library `NAME` built from the sources of
# the module target `MODULE` minus those matching EXCLUDE_REGEX, with the module's include
# directories, definitions and links. The harnesses link it instead of the module when they need
# few of its sources: io's IFC reader (IFC++ and carve, ~70 CPU-seconds under ASan), mesh reader
# (assimp) and image codecs (OpenCV) are no parser a harness reaches.
function(voxnav_fuzz_subset NAME MODULE EXCLUDE_REGEX)
  get_target_property(sources ${MODULE} SOURCES)
  get_target_property(dir ${MODULE} SOURCE_DIR)
  list(FILTER sources EXCLUDE REGEX "${EXCLUDE_REGEX}")
  list(TRANSFORM sources PREPEND ${dir}/)
  add_library(${NAME} STATIC ${sources})
  if(VOXNAV_UNITY)
    set_target_properties(${NAME} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${VOXNAV_UNITY_BATCH})
  endif()
  foreach(property INCLUDE_DIRECTORIES COMPILE_DEFINITIONS LINK_LIBRARIES)
    get_target_property(value ${MODULE} ${property})
    if(value)
      set_property(TARGET ${NAME} PROPERTY ${property} ${value})
    endif()
  endforeach()
  get_target_property(interface_includes ${MODULE} INTERFACE_INCLUDE_DIRECTORIES)
  get_target_property(interface_links ${MODULE} INTERFACE_LINK_LIBRARIES)
  set_property(TARGET ${NAME} PROPERTY INTERFACE_INCLUDE_DIRECTORIES ${interface_includes})
  set_property(TARGET ${NAME} PROPERTY INTERFACE_LINK_LIBRARIES ${interface_links})
endfunction()
