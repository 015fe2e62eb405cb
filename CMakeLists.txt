cmake_minimum_required(VERSION 3.20)
project(millsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
option(MILLSIM_BUILD_TESTS "Build the Catch2 test suite" ON)
# The build machine's own instruction set by default (AVX2/AVX-512 where it has them): about 5 %
# faster than the compiler's generic x86-64 (docs/performance.md). Set it empty for a binary that
# must run on other machines. Plugins get the same flags through the millsim target (Eigen's
# alignment, and with it the layout of its fixed-size types, depends on them).
set(MILLSIM_ARCH "native" CACHE STRING "-march= value for millsim and its plugins; empty: the compiler's default")

# The build tree mirrors the install tree (bin/, lib/, lib/millsim/plugins/) so the kernel finds
# its plugins relative to its own location in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(MILLSIM_PLUGIN_SUBDIR ${CMAKE_INSTALL_LIBDIR}/millsim/plugins)
set(MILLSIM_PLUGIN_BUILD_DIR ${PROJECT_BINARY_DIR}/${MILLSIM_PLUGIN_SUBDIR})

# Checking builds (docs/reliability.md): sanitizers on every target, plugins included, and the
# libFuzzer targets in tests/fuzz. tools/check-build.sh configures them; a Release build has none.
set(MILLSIM_SANITIZE "" CACHE STRING "-fsanitize= list for every target, e.g. address,undefined or thread; empty: none")
option(MILLSIM_FUZZ "Build the libFuzzer targets (tests/fuzz, clang only) and instrument every target for them" OFF)
if(MILLSIM_SANITIZE)
  add_compile_options(-fsanitize=${MILLSIM_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${MILLSIM_SANITIZE})
endif()
if(MILLSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MILLSIM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(yaml-cpp REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(VTK 9 REQUIRED COMPONENTS IOGeometry IOXML CommonCore CommonDataModel)
# gmsh (Debian's libgmsh-dev) ships no CMake package: its C++ API is one header and one library
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(MillsimPlugin)

add_subdirectory(framework)
add_subdirectory(plugins)
# the CLI and every plugin it can load, without the tests: what a user runs (tools/tsan-check.sh)
get_property(millsim_all_plugins GLOBAL PROPERTY MILLSIM_INSTALLED_PLUGINS)
add_custom_target(millsim_runtime)
add_dependencies(millsim_runtime millsim_cli ${millsim_all_plugins})

if(MILLSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MILLSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/millsimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/millsimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/millsim
  PATH_VARS MILLSIM_PLUGIN_SUBDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/millsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/millsimConfig.cmake ${PROJECT_BINARY_DIR}/millsimConfigVersion.cmake
  cmake/MillsimPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/millsim)
install(EXPORT millsimTargets NAMESPACE millsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/millsim)
