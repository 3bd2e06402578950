# voxnav::planning: where to put the scanner (issue 11). Candidate stations on the navigable floor
# of a model, what each candidate sees (line of sight through the simulation module's ray scenes,
# with the scanner model's range, blind cone, incidence and sampling limits), and the selection
# (greedy weighted set cover with a registration constraint, then reverse-delete and 2-for-1 swaps).
# No heavy dependency of its own; Embree reaches it only as simulation's PRIVATE link dependency.
voxnav_add_module(planning
  SOURCES
    src/candidates.cpp
    src/targets.cpp
    src/visibility.cpp
    src/station_planner.cpp
  PUBLIC_DEPS voxnav::core voxnav::sensor voxnav::navigation voxnav::simulation
  PRIVATE_DEPS Threads::Threads)
