# owned by the registration module
# Scan registration (ICP, GICP, NDT) through PCL. PCL is included by the module's .cpp files only;
# the public header speaks ScanCloud, Pose and Eigen. Each PCL method has its own TU
# (src/*_alignment.cpp) so that PCL's registration templates compile in parallel.
voxnav_add_module(registration
  SOURCES
    src/scan_registration.cpp
    src/scan_registration_parameters.cpp
    src/icp_alignment.cpp
    src/gicp_alignment.cpp
    src/ndt_alignment.cpp
    src/levelling.cpp
  PUBLIC_DEPS voxnav::core voxnav::sensor
  PRIVATE_DEPS ${PCL_LIBRARIES})
# PCL's headers and definitions stay on this target; SYSTEM keeps PCL's own warnings out of our
# warning-clean build.
target_include_directories(voxnav_registration SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(voxnav_registration PRIVATE ${PCL_DEFINITIONS})
# PCL_NO_PRECOMPILE, for the NDT TU only: NDT's VoxelGridCovariance (and the k-d tree it holds) is
# compiled here rather than taken from Debian's precompiled instances. Mixing the two broke NDT:
# the leaves map that libpcl_filters fills was destroyed with this TU's idea of its nodes
# (heap-buffer-overflow under ASan; PCL issue #4944 is the same crash). The other three TUs see
# only the declarations of PCL's precompiled templates (k-d tree, search), which is what makes them
# cheaper; ICP and GICP themselves are header templates and are compiled here either way.
set_source_files_properties(src/ndt_alignment.cpp PROPERTIES COMPILE_DEFINITIONS PCL_NO_PRECOMPILE
  # GCC 12 reports -Wmaybe-uninitialized inside Eigen's JacobiSVD inlined into PCL's NDT step
  # (ndt.hpp:128); the middle end reports it although both are SYSTEM headers. A false positive.
  COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
# GCC 12 reports -Warray-bounds inside Eigen's unaligned SSE loads of 3-vectors inlined from PCL's
# SVD transformation estimation (a known false positive); it would be the only warning of the build.
target_compile_options(voxnav_registration PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds>)
