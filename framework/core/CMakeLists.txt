configure_file(include/millsim/version.hpp.in ${PROJECT_BINARY_DIR}/include/millsim/version.hpp @ONLY)

add_library(millsim SHARED
  src/contacts.cpp
  src/error.cpp
  src/mesh_contacts.cpp
  src/params.cpp
  src/plate_surface.cpp
  src/plate_volume.cpp
  src/plugin.cpp
  src/registry.cpp
  src/scenario.cpp
  src/scene.cpp
  src/simulation.cpp
  src/simulation_checks.cpp
  src/simulation_state.cpp
  src/verlet_detector.cpp)
add_library(millsim::millsim ALIAS millsim)
target_include_directories(millsim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(millsim PUBLIC BOOST_DLL_USE_STD_FS)
target_compile_options(millsim PRIVATE -Wall -Wextra -Wpedantic)
# No fused multiply-adds: a loop's vectorised body and its scalar remainder then round alike, so
# that a sphere's or contact's result does not depend on where a thread's range ends.
target_compile_options(millsim PUBLIC -ffp-contract=off)
if(MILLSIM_ARCH)
  include(CheckCXXCompilerFlag)
  string(MAKE_C_IDENTIFIER "MILLSIM_COMPILER_HAS_ARCH_${MILLSIM_ARCH}" arch_check)
  check_cxx_compiler_flag("-march=${MILLSIM_ARCH}" ${arch_check})
  if(NOT ${arch_check})
    message(FATAL_ERROR "the compiler does not accept -march=${MILLSIM_ARCH} (MILLSIM_ARCH); set MILLSIM_ARCH to a "
                        "CPU it knows, or empty for its default")
  endif()
  target_compile_options(millsim PUBLIC -march=${MILLSIM_ARCH})
endif()
target_link_libraries(millsim
  PUBLIC yaml-cpp Eigen3::Eigen Boost::headers ${CMAKE_DL_LIBS}
  PRIVATE OpenMP::OpenMP_CXX)
set_target_properties(millsim PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

install(TARGETS millsim EXPORT millsimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/millsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/millsim/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/millsim)
