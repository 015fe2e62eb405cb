add_library(millsim_app SHARED
  src/bodies.cpp
  src/liner.cpp
  src/liner_2d.cpp
  src/liner_update.cpp
  src/mill.cpp
  src/real_wear.cpp
  src/report.cpp
  src/run.cpp
  src/scenario_file.cpp
  src/state_file.cpp
  src/sweep.cpp
  src/sweep_report.cpp
  src/sweep_run.cpp
  src/sweep_slurm.cpp
  src/timestep.cpp
  src/wear_output.cpp
  src/wear_report.cpp
  src/wear_study.cpp)
add_library(millsim::app ALIAS millsim_app)
# The application's headers are not installed: plugins see the core (and io) only.
target_include_directories(millsim_app PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_options(millsim_app PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(millsim_app
  PUBLIC millsim millsim_io
  PRIVATE OpenMP::OpenMP_CXX ${GMSH_LIBRARY})
target_include_directories(millsim_app PRIVATE ${GMSH_INCLUDE_DIR})
set_target_properties(millsim_app PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

add_executable(millsim_cli cli/main.cpp)
target_link_libraries(millsim_cli PRIVATE millsim_app CLI11::CLI11)
target_compile_options(millsim_cli PRIVATE -Wall -Wextra)
# `millsim wear` runs tools/wear/plot_wear.py, a study tools/wear/plot_study.py, a sweep tools/sweep/plot_sweep.py:
# installed beside the binary, else the source tree's
target_compile_definitions(millsim_cli PRIVATE MILLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(millsim_cli PROPERTIES OUTPUT_NAME millsim
  BUILD_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}" INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

install(TARGETS millsim_app LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS millsim_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/tools/wear/plot_wear.py ${PROJECT_SOURCE_DIR}/tools/wear/plot_study.py
  ${PROJECT_SOURCE_DIR}/tools/sweep/plot_sweep.py DESTINATION ${CMAKE_INSTALL_DATADIR}/millsim/tools)
