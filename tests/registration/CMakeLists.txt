# The registration module: simulated scans of box-script worlds registered back onto each other,
# and the real 3DTK corridor scans (read through io) when shared/data is there.
voxnav_add_test(test_registration
  SOURCES test_scan_registration.cpp
  DEPS voxnav::registration voxnav::simulation voxnav::builders voxnav::io)
