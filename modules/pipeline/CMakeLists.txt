# voxnav::pipeline: the end-to-end workflows the app and the demos run, as library calls that
# return structs and Images: navigate a model (navigable space -> distance field -> routes ->
# pictures), carve scans and evaluate them against a truth model, a building's floor census, the
# pictures of scans, and batches of pictures rendered in parallel. No CLI, no JSON, no files: the
# app writes outputs through io and builds its summaries from the structs.
voxnav_add_module(pipeline
  SOURCES
    src/carve_scans.cpp
    src/carving_study.cpp
    src/station_evaluation.cpp
    src/floor_census.cpp
    src/navigate.cpp
    src/panels.cpp
    src/scan_pictures.cpp
    src/scene.cpp
  PUBLIC_DEPS voxnav::core voxnav::sensor voxnav::navigation voxnav::render voxnav::carving)
