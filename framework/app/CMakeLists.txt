# The application in rooms, lowest first: each includes only its own and lower rooms' headers
# (tests/unit/test_layers.cpp; docs/architecture.md).
add_library(millsim_app SHARED
  src/scene/bodies.cpp
  src/scene/mesh_bodies.cpp
  src/scene/mill_body.cpp
  src/scene/mill_charge.cpp
  src/scene/sphere_bodies.cpp
  src/scene/liner.cpp
  src/scene/liner_2d.cpp
  src/scene/mill.cpp
  src/scene/plate.cpp
  src/scene/timestep.cpp
  src/files/scenario_file.cpp
  src/files/state_file.cpp
  src/files/yaml_file.cpp
  src/report/charge_shape.cpp
  src/report/report.cpp
  src/report/statistics.cpp
  src/wear/calibration.cpp
  src/wear/liner_update.cpp
  src/wear/real_wear.cpp
  src/wear/wear_output.cpp
  src/wear/wear_report.cpp
  src/run/exit_code.cpp
  src/run/provenance.cpp
  src/run/run.cpp
  src/study/calibrate.cpp
  src/study/study_file.cpp
  src/study/study_kit.cpp
  src/study/study_report.cpp
  src/study/wear_study.cpp
  src/sweep/sweep.cpp
  src/sweep/sweep_pool.cpp
  src/sweep/sweep_report.cpp
  src/sweep/sweep_run.cpp
  src/sweep/sweep_slurm.cpp)
add_library(millsim::app ALIAS millsim_app)
# The application's headers are not installed: plugins see the core (and io) only.
target_include_directories(millsim_app PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_options(millsim_app PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(millsim_app
  PUBLIC millsim millsim_io
  PRIVATE OpenMP::OpenMP_CXX ${GMSH_LIBRARY})
target_include_directories(millsim_app PRIVATE ${GMSH_INCLUDE_DIR})
set_target_properties(millsim_app PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

add_executable(millsim_cli cli/main.cpp cli/cli_support.cpp cli/run_command.cpp cli/scenario_commands.cpp
  cli/result_commands.cpp)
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
# the documentation, where `millsim --help` and the messages of an installed millsim point
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
