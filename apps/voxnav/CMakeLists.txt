# The `voxnav` command-line program: one source file per command.

# The office's floor plans are drawn by a program (voxnav_office_dataset), which the demo calls.
add_subdirectory(${PROJECT_SOURCE_DIR}/datasets/office ${CMAKE_CURRENT_BINARY_DIR}/office_dataset)

# The dataset files (the box script, the scanner stations) are compiled in, so `voxnav demo` needs no
# files beside the program.
set(VOXNAV_EMBEDDED_FILES apartment/apartment.boxes apartment/stations.csv)
# So is the page of `voxnav view` (view/: its HTML and our script; three.js is Debian's, copied at run time).
set(VOXNAV_VIEW_FILES index.html voxnav-view.js)
set(embed_deps "")
foreach(f IN LISTS VOXNAV_EMBEDDED_FILES)
  list(APPEND embed_deps ${PROJECT_SOURCE_DIR}/datasets/${f})
endforeach()
foreach(f IN LISTS VOXNAV_VIEW_FILES)
  list(APPEND embed_deps ${CMAKE_CURRENT_SOURCE_DIR}/view/${f})
endforeach()
string(REPLACE ";" "\\;" view_list "${VOXNAV_VIEW_FILES}")
set(embedded_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_datasets.cpp)
string(REPLACE ";" "\\;" embed_list "${VOXNAV_EMBEDDED_FILES}")
add_custom_command(
  OUTPUT ${embedded_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${embedded_cpp} -DROOT=${PROJECT_SOURCE_DIR}/datasets
          "-DFILES=${embed_list}" -DVIEW_ROOT=${CMAKE_CURRENT_SOURCE_DIR}/view "-DVIEW_FILES=${view_list}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_datasets.cmake
  DEPENDS ${embed_deps} ${CMAKE_CURRENT_SOURCE_DIR}/embed_datasets.cmake
  COMMENT "Embedding datasets into voxnav")

add_executable(voxnav
  main.cpp
  cli.cpp
  cmd_build.cpp
  mesh_source.cpp
  cmd_demo.cpp
  demo_office.cpp
  cmd_floorplan.cpp
  cmd_info.cpp
  cmd_navigate.cpp
  navigation_job.cpp
  cmd_render.cpp
  cmd_simulate.cpp
  scanner_options.cpp
  actor_options.cpp
  output_formats.cpp
  cmd_plan.cpp
  cmd_study.cpp
  study_job.cpp
  cmd_register.cpp
  cmd_carve.cpp
  carving_job.cpp
  demo_carving.cpp
  render_inputs.cpp
  json_summary.cpp
  cmd_export.cpp
  view_page.cpp
  ${embedded_cpp})
target_include_directories(voxnav PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(voxnav PRIVATE
  voxnav::core voxnav::io voxnav::builders voxnav::navigation voxnav::render voxnav::simulation voxnav::registration voxnav::carving
  voxnav::pipeline voxnav::planning voxnav_office_dataset
  CLI11::CLI11 nlohmann_json::nlohmann_json voxnav_warnings voxnav_sanitize)

# The command files share most of what they compile (CLI11's and nlohmann-json's templates, Eigen,
# our headers): built as two unity batches (one per core), the program compiles that twice instead
# of sixteen times: 80 CPU s instead of 233 s from scratch (docs/building.md). A change to one
# command file then recompiles its batch (about 40 s); -DVOXNAV_APP_UNITY=OFF for file-by-file.
option(VOXNAV_APP_UNITY "Build the voxnav program's sources as two unity batches" ON)
if(VOXNAV_APP_UNITY)
  set_target_properties(voxnav PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 14)
  set_source_files_properties(${embedded_cpp} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
