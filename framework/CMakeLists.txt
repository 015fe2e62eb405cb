configure_file(include/millsim/version.hpp.in ${PROJECT_BINARY_DIR}/include/millsim/version.hpp @ONLY)

add_library(millsim SHARED
  src/bodies.cpp
  src/contacts.cpp
  src/error.cpp
  src/meshes.cpp
  src/liner.cpp
  src/mill.cpp
  src/mesh_contacts.cpp
  src/params.cpp
  src/plugin.cpp
  src/registry.cpp
  src/report.cpp
  src/scenario.cpp
  src/scene.cpp
  src/simulation.cpp
  src/state.cpp
  src/verlet_detector.cpp
  src/hdf5.cpp
  src/timestep.cpp)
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
  PRIVATE OpenMP::OpenMP_CXX HDF5::HDF5 VTK::IOGeometry VTK::IOXML VTK::CommonDataModel VTK::CommonCore)
set_target_properties(millsim PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

add_executable(millsim_cli cli/main.cpp)
target_link_libraries(millsim_cli PRIVATE millsim CLI11::CLI11)
target_compile_options(millsim_cli PRIVATE -Wall -Wextra)
set_target_properties(millsim_cli PROPERTIES OUTPUT_NAME millsim
  BUILD_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}" INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

install(TARGETS millsim EXPORT millsimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS millsim_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/millsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/millsim/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/millsim)
