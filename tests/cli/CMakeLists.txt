# End-to-end tests of the `voxnav` program: exit codes, messages, outputs.
voxnav_add_test(test_cli
  SOURCES test_cli.cpp test_cli_navigate.cpp test_cli_floorplan.cpp test_cli_office.cpp test_cli_carve.cpp test_cli_register.cpp
    test_cli_failures.cpp test_cli_plan.cpp test_cli_mesh.cpp test_cli_floorplan_styles.cpp test_cli_hostile.cpp test_cli_json.cpp test_cli_limits.cpp test_cli_view.cpp
  DEPS voxnav::core voxnav::io nlohmann_json::nlohmann_json voxnav_office_dataset)
target_compile_definitions(test_cli PRIVATE VOXNAV_EXE="$<TARGET_FILE:voxnav>"
  VOXNAV_SUMMARY_SCHEMA="${PROJECT_SOURCE_DIR}/docs/voxnav-summary.schema.json")
add_dependencies(test_cli voxnav)
