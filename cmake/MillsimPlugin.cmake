# millsim_add_plugin(<target> KIND <kind> SOURCES <files...> [LINK <targets...>] [OUTPUT_DIR <dir>] [INSTALL])
# Builds one plugin shared library named millsim_plugin_<kind>_<name> in the plugin folder,
# linked to the core (millsim::millsim) and to LINK (e.g. millsim::io for HDF5 and VTK output).
# Used in-tree and, through find_package(millsim), by out-of-tree plugins.
function(millsim_add_plugin target)
  cmake_parse_arguments(P "INSTALL" "KIND;OUTPUT_DIR" "SOURCES;LINK" ${ARGN})
  if(NOT P_KIND)
    message(FATAL_ERROR "millsim_add_plugin(${target}): KIND is required")
  endif()
  add_library(${target} MODULE ${P_SOURCES})
  if(TARGET millsim::millsim)
    target_link_libraries(${target} PRIVATE millsim::millsim)
  else()
    target_link_libraries(${target} PRIVATE millsim)
  endif()
  if(P_LINK)
    target_link_libraries(${target} PRIVATE ${P_LINK})
  endif()
  if(TARGET OpenMP::OpenMP_CXX)
    target_link_libraries(${target} PRIVATE OpenMP::OpenMP_CXX)
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME millsim_plugin_${P_KIND}_${target}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(P_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${P_OUTPUT_DIR})
  elseif(DEFINED MILLSIM_PLUGIN_BUILD_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MILLSIM_PLUGIN_BUILD_DIR})
  endif()
  if(DEFINED MILLSIM_PLUGIN_SUBDIR)
    set_target_properties(${target} PROPERTIES
      BUILD_RPATH "$ORIGIN/../.." INSTALL_RPATH "$ORIGIN/../..")
  endif()
  if(P_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION ${MILLSIM_PLUGIN_SUBDIR})
    # the build's own plugins, for the targets that must be built before the tests run
    set_property(GLOBAL APPEND PROPERTY MILLSIM_INSTALLED_PLUGINS ${target})
  endif()
endfunction()
