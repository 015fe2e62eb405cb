# An out-of-tree wear model, built against an installed millsim (docs/writing-wear-models.md).
cmake_minimum_required(VERSION 3.20)
project(impact_power LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(millsim 0.1 REQUIRED)

# Builds millsim_plugin_wear_impact_power.so in this build folder.
millsim_add_plugin(impact_power KIND wear SOURCES impact_power.cpp)

# Its test against a hand computation (docs/writing-wear-models.md#6-test-it), where Catch2 2 is
# installed (Debian: catch2): `ctest --test-dir <this build folder>` runs it.
option(IMPACT_POWER_TESTS "build the plugin's test where Catch2 is found" ON)
if(IMPACT_POWER_TESTS)
  find_package(Catch2 2 QUIET)
endif()
if(IMPACT_POWER_TESTS AND Catch2_FOUND)
  enable_testing()
  add_executable(test_impact_power test_impact_power.cpp)
  target_link_libraries(test_impact_power PRIVATE millsim::millsim Catch2::Catch2)
  target_compile_definitions(test_impact_power PRIVATE IMPACT_POWER_LIBRARY="$<TARGET_FILE:impact_power>")
  add_dependencies(test_impact_power impact_power)
  add_test(NAME impact_power COMMAND test_impact_power)
endif()
