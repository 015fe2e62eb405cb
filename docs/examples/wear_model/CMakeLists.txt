# An out-of-tree wear model, built against an installed millsim (docs/writing-wear-models.md).
cmake_minimum_required(VERSION 3.20)
project(impact_power LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(millsim 0.1 REQUIRED)

# Builds millsim_plugin_wear_impact_power.so in this build folder.
millsim_add_plugin(impact_power KIND wear SOURCES impact_power.cpp)
