# The installed package: `cmake --install <build> --prefix P` puts
#   P/include/voxnav/<module>/*.h, P/lib/libvoxnav_<module>.a,
#   P/lib/cmake/voxnav/{voxnavConfig,voxnavConfigVersion,voxnavTargets*}.cmake
# so that another project says find_package(voxnav REQUIRED) and links voxnav::<module>. The
# modules install themselves (voxnav_add_module); this file adds the export set and the config,
# which finds the dependencies of the static libraries' link interfaces again.
include(CMakePackageConfigHelpers)

set(VOXNAV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/voxnav CACHE STRING
    "Where the voxnav package config is installed, relative to the prefix")

# voxnav_sanitize is in every module's PUBLIC interface; exported (as voxnav::sanitize) so that an
# installed sanitizer build passes -fsanitize on to its consumers. It is empty otherwise.
set_target_properties(voxnav_sanitize PROPERTIES EXPORT_NAME sanitize)
install(TARGETS voxnav_sanitize EXPORT voxnavTargets)

install(EXPORT voxnavTargets NAMESPACE voxnav:: DESTINATION ${VOXNAV_INSTALL_CMAKEDIR})

# Written at the end of configuration (deferred), when every module has registered itself.
set(_voxnav_config_in ${CMAKE_CURRENT_LIST_DIR}/voxnavConfig.cmake.in)
function(_voxnav_write_package_config)
  get_property(VOXNAV_INSTALLED_MODULES GLOBAL PROPERTY VOXNAV_MODULES)
  configure_package_config_file(${_voxnav_config_in} ${CMAKE_BINARY_DIR}/voxnavConfig.cmake
    INSTALL_DESTINATION ${VOXNAV_INSTALL_CMAKEDIR})
  # 0.x: a minor version may change the API.
  write_basic_package_version_file(${CMAKE_BINARY_DIR}/voxnavConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL _voxnav_write_package_config)
install(FILES ${CMAKE_BINARY_DIR}/voxnavConfig.cmake ${CMAKE_BINARY_DIR}/voxnavConfigVersion.cmake
  DESTINATION ${VOXNAV_INSTALL_CMAKEDIR})
