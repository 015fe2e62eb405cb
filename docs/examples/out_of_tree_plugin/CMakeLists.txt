# An out-of-tree wear-model plugin, built against an installed millsim (docs/writing-plugins.md).
cmake_minimum_required(VERSION 3.20)
project(impact_counter LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(millsim 0.1 REQUIRED)

# Builds millsim_plugin_wear_impact_counter.so in this build folder.
millsim_add_plugin(impact_counter KIND wear SOURCES impact_counter.cpp)
