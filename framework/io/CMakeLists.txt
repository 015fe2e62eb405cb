add_library(millsim_io SHARED
  src/csv.cpp
  src/hdf5.cpp
  src/meshes.cpp)
add_library(millsim::io ALIAS millsim_io)
target_include_directories(millsim_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(millsim_io PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(millsim_io
  PUBLIC millsim
  PRIVATE HDF5::HDF5 VTK::IOGeometry VTK::IOXML VTK::CommonDataModel VTK::CommonCore)
set_target_properties(millsim_io PROPERTIES EXPORT_NAME io
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

install(TARGETS millsim_io EXPORT millsimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/millsim/io DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/millsim FILES_MATCHING PATTERN "*.hpp")
