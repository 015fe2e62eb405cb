# libFuzzer targets (docs/reliability.md#fuzzing), built with -DMILLSIM_FUZZ=ON (tools/check-build.sh).
# tools/fuzz.sh TARGET SECONDS runs one on its seeds (tests/fuzz/seeds.txt) and regression inputs.
set(MILLSIM_FUZZ_TARGETS fuzz_scenario fuzz_overrides fuzz_study fuzz_csv fuzz_stl fuzz_state)
get_property(fuzz_plugins GLOBAL PROPERTY MILLSIM_INSTALLED_PLUGINS)
foreach(target ${MILLSIM_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE millsim_app)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE MILLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz
    BUILD_RPATH "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
  add_dependencies(${target} ${fuzz_plugins})
endforeach()
target_link_libraries(fuzz_state PRIVATE HDF5::HDF5)  # checks that an input leaves no HDF5 object open
add_custom_target(fuzz_targets DEPENDS ${MILLSIM_FUZZ_TARGETS})
