# The registration module: simulated scans of box-script worlds registered back onto each other.
voxnav_add_test(test_registration
  SOURCES test_scan_registration.cpp
  DEPS voxnav::registration voxnav::scan voxnav::builders)
