find_package(Catch2 2 REQUIRED)
include(Catch)

# Test plugin libraries, each set in its own folder so that the broken ones (duplicates,
# version mismatch, no symbol, other CPU flags) never sit on the default search path.
set(TEST_PLUGIN_SETS ${PROJECT_BINARY_DIR}/tests/plugin-sets)
function(add_test_plugin target set name)
  millsim_add_plugin(${target} KIND test SOURCES plugins/test_plugins.cpp OUTPUT_DIR ${TEST_PLUGIN_SETS}/${set})
  target_compile_definitions(${target} PRIVATE TEST_PLUGIN_NAME="${name}" ${ARGN})
endfunction()
add_test_plugin(test_wear kinds test_wear TEST_PLUGIN_KIND_WEAR=1)
add_test_plugin(test_kinematics kinds test_kinematics TEST_PLUGIN_KIND_WEAR=1 TEST_PLUGIN_KINEMATICS=1)
add_test_plugin(test_smoother kinds test_smoother TEST_PLUGIN_KIND_SMOOTHER=1)
add_test_plugin(test_duplicate_a duplicate twin)
add_test_plugin(test_duplicate_b duplicate twin)
add_test_plugin(test_old_api version old_api TEST_PLUGIN_API=0)
add_test_plugin(test_no_symbol nosymbol no_symbol TEST_PLUGIN_NO_SYMBOL=1)
add_test_plugin(test_other_cpu cpu other_cpu TEST_PLUGIN_EIGEN_ALIGNMENT=1)
add_test_plugin(test_impacts units test_impacts TEST_PLUGIN_KIND_WEAR=1 TEST_PLUGIN_IMPACTS=1)
add_test_plugin(test_unoptimised unoptimised test_unoptimised TEST_PLUGIN_KIND_WEAR=1)
target_compile_options(test_unoptimised PRIVATE -O0)  # after the build type's -O2: __OPTIMIZE__ is not defined
set(TEST_PLUGINS test_wear test_kinematics test_smoother test_duplicate_a test_duplicate_b test_old_api test_no_symbol test_other_cpu
    test_impacts test_unoptimised)
get_property(MILLSIM_PLUGINS GLOBAL PROPERTY MILLSIM_INSTALLED_PLUGINS)  # every plugin under plugins/

add_library(millsim_test_main OBJECT test_main.cpp)
target_link_libraries(millsim_test_main PUBLIC Catch2::Catch2)

# One executable per label; every Catch2 case becomes a ctest test through catch_discover_tests.
function(add_millsim_tests target label)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE millsim_app millsim_test_main Catch2::Catch2)
  # the plugins' own headers, e.g. <wear/finnie/finnie_formula.hpp>: tests reach a model's formula there
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
  target_compile_definitions(${target} PRIVATE
    MILLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MILLSIM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    MILLSIM_CLI="$<TARGET_FILE:millsim_cli>"
    MILLSIM_TEST_PLUGIN_SETS="${TEST_PLUGIN_SETS}"
    MILLSIM_CMAKE_COMMAND="${CMAKE_COMMAND}")
  set_target_properties(${target} PROPERTIES BUILD_RPATH "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
  add_dependencies(${target} millsim_cli ${TEST_PLUGINS} ${MILLSIM_PLUGINS})
  # --warn NoTests: a ctest entry whose name matches no case fails instead of passing silently
  catch_discover_tests(${target} TEST_PREFIX "${label}: " EXTRA_ARGS --warn NoTests PROPERTIES LABELS ${label}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
endfunction()

add_millsim_tests(millsim_unit_tests unit
  unit/test_params.cpp
  unit/test_registry.cpp
  unit/test_scenario_errors.cpp
  unit/test_overrides.cpp
  unit/test_geometry.cpp
  unit/test_detectors.cpp
  unit/test_liner.cpp
  unit/test_report.cpp
  unit/test_layers.cpp
  unit/test_wear_kit.cpp
  unit/test_wear_report.cpp
  unit/test_real_wear.cpp
  unit/test_liner_update.cpp
  unit/test_smoothers.cpp
  unit/test_hdf5.cpp
  unit/test_provenance.cpp)
target_link_libraries(millsim_unit_tests PRIVATE HDF5::HDF5)  # test_hdf5.cpp writes shapes millsim never writes
add_millsim_tests(millsim_physics_tests physics
  physics/test_basic_physics.cpp
  physics/test_analytic.cpp
  physics/test_restitution.cpp
  physics/test_mesh_contacts.cpp
  physics/test_stability.cpp
  physics/test_hertz_mindlin.cpp
  physics/test_tangential.cpp
  physics/test_coulomb.cpp
  physics/test_kinematics.cpp
  physics/test_facet_tally.cpp
  physics/test_wear_models.cpp)
add_millsim_tests(millsim_scenario_tests scenario
  scenario/test_cli.cpp
  scenario/test_energy_balance.cpp
  scenario/test_threads.cpp
  scenario/test_state.cpp
  scenario/test_reorder.cpp
  scenario/test_recorders.cpp
  scenario/test_mill.cpp
  scenario/test_wear_run.cpp
  scenario/test_wear_study.cpp
  scenario/test_sweep.cpp
  scenario/test_bad_input.cpp)
target_link_libraries(millsim_scenario_tests PRIVATE VTK::IOXML VTK::CommonDataModel VTK::CommonCore)
add_millsim_tests(millsim_slurm_tests slurm
  scenario/test_sweep_slurm.cpp)
add_millsim_tests(millsim_allocation_tests scenario
  scenario/test_allocation.cpp)
target_link_libraries(millsim_allocation_tests PRIVATE OpenMP::OpenMP_CXX)
add_millsim_tests(millsim_slow_tests slow
  slow/test_out_of_tree.cpp
  slow/test_column.cpp
  slow/test_mesh_resolution.cpp
  slow/test_kill_resume.cpp)
# tools/fuzz.sh's placement of findings, with a stub for the fuzz target (no sanitizer build needed)
add_test(NAME "unit: tools/fuzz.sh places a finding that does not crash on replay by its fuzzing process's report"
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/fuzz/test_fuzz_placement.sh)
set_tests_properties("unit: tools/fuzz.sh places a finding that does not crash on replay by its fuzzing process's report"
  PROPERTIES LABELS unit)
# docs/writing-wear-models.md's commands, top to bottom, against an install of this build
add_test(NAME "slow: the wear-model tutorial runs top to bottom"
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tutorials/test_wear_model_tutorial.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties("slow: the wear-model tutorial runs top to bottom" PROPERTIES LABELS slow)
# tools/check-sizes.py (the size rule of docs/architecture.md) on a made-up tree, then on framework/
add_test(NAME "unit: tools/check-sizes.py finds a long file and long functions, and framework/ keeps the size rule"
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/test_check_sizes.sh)
set_tests_properties("unit: tools/check-sizes.py finds a long file and long functions, and framework/ keeps the size rule"
  PROPERTIES LABELS unit)
# tools/liners/valley_seats.py on V valleys of known flank angles (Debian's python3 with numpy:
# tools/install-deps.sh)
add_test(NAME "unit: tools/liners/valley_seats.py reads the flank angles of known V valleys to 0.1 degree and their locking"
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/test_valley_seats.py)
set_tests_properties("unit: tools/liners/valley_seats.py reads the flank angles of known V valleys to 0.1 degree and their locking"
  PROPERTIES LABELS unit)
# tools/lab-mill/liner_name.py: the one reader of which liner a lab scenario (or run) names
add_test(NAME "unit: tools/lab-mill/liner_name.py reads the mill body's liner profile from the YAML"
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/test_liner_name.py)
set_tests_properties("unit: tools/lab-mill/liner_name.py reads the mill body's liner profile from the YAML"
  PROPERTIES LABELS unit)
# tools/liners/make_lab_liners.py: version 2 of the Perfecto stand-in follows its rules, and the
# committed lab liners are what the generator writes (version 1 unchanged)
add_test(NAME "unit: the lab liners: perfecto_abab_v2 is the smallest base that locks no ball, and make_lab_liners.py writes every committed liner"
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/test_lab_liners.py)
set_tests_properties("unit: the lab liners: perfecto_abab_v2 is the smallest base that locks no ball, and make_lab_liners.py writes every committed liner"
  PROPERTIES LABELS unit)
