# owned by the registration module
# Scan registration (ICP, GICP, NDT) through PCL. PCL is included by src/scan_registration.cpp
# only; the public header speaks ScanCloud, Pose and Eigen.
voxnav_add_module(registration
  SOURCES
    src/scan_registration.cpp
    src/scan_registration_parameters.cpp
  PUBLIC_DEPS voxnav::core voxnav::sensor
  PRIVATE_DEPS ${PCL_LIBRARIES})
# PCL's headers and definitions stay on this target; SYSTEM keeps PCL's own warnings out of our
# warning-clean build.
target_include_directories(voxnav_registration SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
# PCL_NO_PRECOMPILE: PCL's templates (NDT's VoxelGridCovariance, the k-d trees) are compiled here
# rather than taken from Debian's precompiled instances. Mixing the two broke NDT: the leaves map
# that libpcl_filters fills was destroyed with this TU's idea of its nodes (heap-buffer-overflow
# under ASan; PCL issue #4944 is the same crash). The cost is a slower compile of this one TU.
target_compile_definitions(voxnav_registration PRIVATE ${PCL_DEFINITIONS} PCL_NO_PRECOMPILE)
# GCC 12 reports -Warray-bounds inside Eigen's unaligned SSE loads of 3-vectors inlined from PCL's
# SVD transformation estimation (a known false positive); it would be the only warning of the build.
target_compile_options(voxnav_registration PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds>)
