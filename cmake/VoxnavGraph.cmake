# The module graph, written down and checked.
#
# At the end of configuration (a deferred call, so every module is defined) this walks, for every
# module registered by voxnav_add_module, the closure of what it links: LINK_LIBRARIES and
# INTERFACE_LINK_LIBRARIES of our targets and of the imported targets they name, with
# $<LINK_ONLY:...> (a static library's PRIVATE dependencies, which its consumers link too) and
# $<BUILD_INTERFACE:...> unwrapped. The closures and the rules below go to
# ${CMAKE_BINARY_DIR}/voxnav_module_graph.cmake; the ctest ModuleGraph.* runs
# cmake/check_module_graph.cmake on that file and on the public headers (modules/*/include).
#
# The rules are a table that new modules extend: one "module|library regex" entry per forbidden
# pair. A module of the table that is not configured is skipped; a configured module that is not in
# the table is only listed (no rule, no failure). The regex is matched against each item of the
# closure: a target name (embree, pcl_common, opencv_core, assimp::assimp) or a library file.
set(VOXNAV_FORBIDDEN_LINKS
  # The issue's rule: no module linking a ray tracer it does not use.
  "carving|embree" "navigation|embree" "io|embree" "render|embree"
  # The modules on Eigen alone (and carving and navigation, which need nothing heavier).
  "core|embree" "core|pcl_|libpcl" "core|opencv" "core|assimp"
  "sensor|embree" "sensor|pcl_|libpcl" "sensor|opencv" "sensor|assimp"
  "navigation|pcl_|libpcl" "navigation|opencv" "navigation|assimp"
  "carving|pcl_|libpcl" "carving|opencv" "carving|assimp"
  # pipeline runs the workflows on values; it draws (render: OpenCV) but never ray-casts or reads files.
  "pipeline|embree" "pipeline|pcl_|libpcl" "pipeline|assimp"
  # planning chooses scanner stations on values: it may cast rays (simulation, so Embree reaches it as
  # simulation's PRIVATE link dependency) but reads no file and draws nothing.
  "planning|pcl_|libpcl" "planning|opencv" "planning|assimp"
  # IFC++ and its carve are io's alone (ifc_import.cpp).
  "core|IfcPlusPlus|carve" "sensor|IfcPlusPlus|carve" "navigation|IfcPlusPlus|carve" "carving|IfcPlusPlus|carve"
  "pipeline|IfcPlusPlus|carve" "planning|IfcPlusPlus|carve")
# Pairs that must hold, so the check cannot pass by matching nothing (a renamed target, say).
set(VOXNAV_REQUIRED_LINKS "simulation|embree" "io|pcl_|libpcl" "io|IfcPlusPlus")
# Public headers (modules/*/include) must not include these, directly or through our own headers.
set(VOXNAV_FORBIDDEN_HEADERS "pcl/" "embree[0-9]*/" "opencv2?/" "assimp/" "flann/" "vtk" "ifcpp/" "carve/")

# Strips generator expressions down to what they may link: $<LINK_ONLY:x>, $<BUILD_INTERFACE:x>,
# $<TARGET_NAME_IF_EXISTS:x> and conditions $<cond:x> give x; $<INSTALL_INTERFACE:x> gives nothing.
function(_voxnav_link_items out)
  set(result "")
  foreach(item IN LISTS ARGN)
    if(item MATCHES "^::@")  # directory markers target_link_libraries inserts
      continue()
    endif()
    if(item MATCHES "\\$<INSTALL_INTERFACE:")
      continue()
    endif()
    set(prev "")
    while(NOT item STREQUAL prev)
      set(prev "${item}")
      string(REGEX REPLACE "\\$<[A-Za-z_]+:([^$<>]*)>" "\\1" item "${item}")
      string(REGEX REPLACE "\\$<\\$<[^<>]*>:([^$<>]*)>" "\\1" item "${item}")
    endwhile()
    if(NOT item STREQUAL "")
      list(APPEND result "${item}")
    endif()
  endforeach()
  set(${out} "${result}" PARENT_SCOPE)
endfunction()

# The link closure of target `tgt` (target names, resolved aliases, and library files/flags).
function(_voxnav_link_closure tgt out)
  set(seen "")
  set(queue "${tgt}")
  while(queue)
    list(POP_FRONT queue t)
    if(TARGET "${t}")
      get_target_property(aliased "${t}" ALIASED_TARGET)
      if(aliased)
        set(t "${aliased}")
      endif()
    endif()
    if("${t}" IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${t}")
    if(NOT TARGET "${t}")
      continue()
    endif()
    set(deps "")
    get_target_property(imported "${t}" IMPORTED)
    get_target_property(type "${t}" TYPE)
    set(props INTERFACE_LINK_LIBRARIES)
    if(NOT imported AND NOT type STREQUAL "INTERFACE_LIBRARY")
      list(APPEND props LINK_LIBRARIES)
    endif()
    if(imported)
      list(APPEND props IMPORTED_LINK_INTERFACE_LIBRARIES IMPORTED_LINK_DEPENDENT_LIBRARIES)
      if(CMAKE_BUILD_TYPE)
        string(TOUPPER "${CMAKE_BUILD_TYPE}" cfg)
        list(APPEND props IMPORTED_LINK_INTERFACE_LIBRARIES_${cfg} IMPORTED_LINK_DEPENDENT_LIBRARIES_${cfg})
      endif()
    endif()
    foreach(p IN LISTS props)
      get_target_property(v "${t}" ${p})
      if(v)
        list(APPEND deps ${v})
      endif()
    endforeach()
    _voxnav_link_items(deps ${deps})
    list(APPEND queue ${deps})
  endwhile()
  list(REMOVE_ITEM seen "${tgt}")
  set(${out} "${seen}" PARENT_SCOPE)
endfunction()

function(voxnav_write_module_graph)
  get_property(modules GLOBAL PROPERTY VOXNAV_MODULES)
  set(text "# Written by cmake/VoxnavGraph.cmake at configure time; read by cmake/check_module_graph.cmake.\n")
  string(APPEND text "set(VOXNAV_MODULES \"${modules}\")\n")
  foreach(m IN LISTS modules)
    _voxnav_link_closure(voxnav_${m} closure)
    string(REPLACE "\"" "" closure "${closure}")
    string(APPEND text "set(VOXNAV_LINKS_${m} \"${closure}\")\n")
  endforeach()
  foreach(v VOXNAV_FORBIDDEN_LINKS VOXNAV_REQUIRED_LINKS VOXNAV_FORBIDDEN_HEADERS)
    string(APPEND text "set(${v} \"${${v}}\")\n")
  endforeach()
  file(WRITE ${CMAKE_BINARY_DIR}/voxnav_module_graph.cmake "${text}")
endfunction()

cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL voxnav_write_module_graph)

# voxnav_add_module_graph_tests(): the two ctest entries (called where the tests are configured).
function(voxnav_add_module_graph_tests)
  foreach(what links headers)
    add_test(NAME ModuleGraph.${what}
      COMMAND ${CMAKE_COMMAND} -DCHECK=${what} -DGRAPH=${CMAKE_BINARY_DIR}/voxnav_module_graph.cmake
              -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_module_graph.cmake)
  endforeach()
endfunction()
