# Fuzzing (docs/fuzzing.md). harnesses.cpp holds one body per parser; it is compiled into
#  - with VOXNAV_FUZZ (preset `fuzz`, clang): one libFuzzer program per harness, fuzz_<name>, all
#    built by the target `voxnav_fuzzers`; scripts/setup.sh fuzz runs them on the corpora here;
#  - with VOXNAV_BUILD_TESTS (every other preset): the gtest `test_fuzz_corpus`, which feeds every
#    file of corpus/<name>/ and regressions/<name>/ through the same bodies (no libFuzzer).
set(VOXNAV_FUZZ_HARNESSES box_script nrrd pcd ply e57 ptx threedtk stations floorplan_config mlstruct routes)

if(VOXNAV_FUZZ)
  # io without the IFC reader, the mesh reader/writer and the image codecs (none is a parser a
  # harness reaches): ifc_import.cpp alone is ~70 CPU-seconds under ASan.
  voxnav_fuzz_subset(voxnav_fuzz_io voxnav_io "src/(ifc_import|mesh_import|mesh_export|image_file)\\.cpp$")
  add_library(voxnav_fuzz_harnesses STATIC harnesses.cpp)
  target_link_libraries(voxnav_fuzz_harnesses PUBLIC voxnav_fuzz_io voxnav::builders voxnav::core)
  add_custom_target(voxnav_fuzzers)
  foreach(name ${VOXNAV_FUZZ_HARNESSES})
    string(REPLACE "_" ";" words ${name})
    set(body "fuzz")
    foreach(word ${words})
      string(SUBSTRING ${word} 0 1 first)
      string(TOUPPER ${first} first)
      string(SUBSTRING ${word} 1 -1 rest)
      string(APPEND body ${first}${rest})
    endforeach()
    if(name STREQUAL "e57")
      set(body fuzzE57)
    elseif(name STREQUAL "threedtk")
      set(body fuzzThreeDtk)
    endif()
    add_executable(fuzz_${name} fuzz_main.cpp)
    target_compile_definitions(fuzz_${name} PRIVATE VOXNAV_FUZZ_HARNESS=${body})
    target_link_libraries(fuzz_${name} PRIVATE voxnav_fuzz_harnesses)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(voxnav_fuzzers fuzz_${name})
  endforeach()
endif()

if(VOXNAV_BUILD_TESTS AND NOT VOXNAV_FUZZ)
  voxnav_add_test(test_fuzz_corpus
    SOURCES test_corpus_replay.cpp harnesses.cpp
    DEPS voxnav::io voxnav::builders)
  target_compile_definitions(test_fuzz_corpus PRIVATE VOXNAV_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

# The seed writer (make_corpus.cpp): built on request only, `ninja fuzz_make_corpus`, then
# `build/release/tests/fuzz/fuzz_make_corpus tests/fuzz/corpus` (docs/fuzzing.md).
if(NOT VOXNAV_FUZZ)
  add_executable(fuzz_make_corpus EXCLUDE_FROM_ALL make_corpus.cpp)
  target_link_libraries(fuzz_make_corpus PRIVATE voxnav::io voxnav_warnings)
endif()
