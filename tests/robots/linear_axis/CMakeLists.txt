# SPDX-License-Identifier: GPL-3.0-or-later
# The tests' third robot, a module in its own folder: its configuration, drive, channels and
# machine, and the programs that register it (one line each).
add_library(nacelle_linear_axis STATIC linear_axis_config.cpp linear_axis_machine.cpp
                                       linear_axis_module.cpp)
target_include_directories(nacelle_linear_axis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_linear_axis PUBLIC nacelle::rt PRIVATE nacelle_warnings)

add_executable(nacelle-rt-linear-axis rt_main.cpp)
target_link_libraries(nacelle-rt-linear-axis PRIVATE nacelle_linear_axis nacelle_rt_host
                                                     nacelle_warnings)

