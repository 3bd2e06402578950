# Fuzzing (docs/fuzzing.md). harnesses.cpp holds one body per parser; it is compiled into
#  - with VOXNAV_FUZZ (preset `fuzz`, clang): the libFuzzer program voxnav_fuzz with a link
#    fuzz_<name> per harness (target `voxnav_fuzzers`); scripts/setup.sh fuzz runs them on the corpora;
#  - with VOXNAV_BUILD_TESTS (every other preset): the gtest `test_fuzz_corpus`, which feeds every
#    file of corpus/<name>/ and regressions/<name>/ through the same bodies (no libFuzzer).
set(VOXNAV_FUZZ_HARNESSES box_script nrrd pcd ply e57 ptx threedtk stations floorplan_config mlstruct routes)

if(VOXNAV_FUZZ)
  # io without the IFC reader, the mesh reader/writer and the image codecs, builders without the
  # mesh voxelizer and the BIM filter (none is a parser a harness reaches): ifc_import.cpp alone is
  # ~70 CPU-seconds under ASan.
  voxnav_fuzz_subset(voxnav_fuzz_io voxnav_io "src/(ifc_import|mesh_import|mesh_export|image_file)\\.cpp$")
  voxnav_fuzz_subset(voxnav_fuzz_builders voxnav_builders "src/(mesh_voxelizer|bim_elements)\\.cpp$")
  # One program for every harness (fuzz_main.cpp), called through a link per harness: fuzz_<name>.
  add_executable(voxnav_fuzz fuzz_main.cpp harnesses.cpp)
  target_link_libraries(voxnav_fuzz PRIVATE voxnav_fuzz_io voxnav_fuzz_builders voxnav::core)
  target_link_options(voxnav_fuzz PRIVATE -fsanitize=fuzzer)
  foreach(name ${VOXNAV_FUZZ_HARNESSES})
    add_custom_command(TARGET voxnav_fuzz POST_BUILD
      COMMAND ${CMAKE_COMMAND} -E create_symlink voxnav_fuzz fuzz_${name}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} VERBATIM)
  endforeach()
  add_custom_target(voxnav_fuzzers DEPENDS voxnav_fuzz)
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
