# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)
project(nacelle VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries also go into LinuxCNC HAL components, which are shared objects.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(NACELLE_BUILD_TESTS "Build the unit, integration and ui tests" ON)
option(NACELLE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(NACELLE_WERROR "Treat warnings in our code as errors" OFF)
# The libraries' and programs' many files compiled in batches: each batch parses Eigen, Qt and
# QCustomPlot, CLI11 and nlohmann-json once instead of once a file (most of a build's time).
option(NACELLE_UNITY_BUILD "Compile multi-file targets in batches (faster full builds)" ON)
set(CMAKE_UNITY_BUILD ${NACELLE_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
# And the console's headers (all of Qt Widgets, through qcustomplot.h), precompiled once per
# target: ten seconds a batch without. (The command-line programs' CLI11 and json are not: a
# precompiled header of theirs cost more than it saved, measured over a whole build.)
option(NACELLE_PCH "Precompile the headers the console's files all parse" ON)

# AddressSanitizer + UndefinedBehaviorSanitizer for every target (the "asan" preset): memory
# errors and undefined behaviour stop the test that meets them.
option(NACELLE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(NACELLE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings apply to our targets only (not to imported headers, which come in as SYSTEM).
add_library(nacelle_warnings INTERFACE)
target_compile_options(nacelle_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                  -Wno-sign-conversion -Wnon-virtual-dtor
                                                  -Wold-style-cast -Woverloaded-virtual)
if(NACELLE_WERROR)
  target_compile_options(nacelle_warnings INTERFACE -Werror)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Where the programs find robot configs when not installed: the source tree.
set(NACELLE_RESOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/resources")

# The layers' arrows (core's model, plant, program, experiment; rt's link, config, drives,
# loop, machine; ui; app), written down once: a wrong include fails the configure, and every
# build checks again (an include added since).
include(cmake/check_layers.cmake)
nacelle_check_layers(${PROJECT_SOURCE_DIR})
add_custom_target(layer_check ALL
                  COMMAND ${CMAKE_COMMAND} -DNACELLE_SOURCE_DIR=${PROJECT_SOURCE_DIR} -P
                          ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
                  COMMENT "Checking the layers' includes" VERBATIM)

add_subdirectory(core)
add_subdirectory(rt)
add_subdirectory(ui)
add_subdirectory(app)
include(cmake/Install.cmake)

if(NACELLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
