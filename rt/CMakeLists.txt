# SPDX-License-Identifier: GPL-3.0-or-later
# Around the core, three libraries: the configuration, the shared-memory link, and the RT
# process's machine with its loop.
find_package(yaml-cpp REQUIRED)

# Robot configuration files and programs, each read through one checked reader
# (config/text_file).
add_library(nacelle_config
  config/config_value.cpp
  config/drive_setup.cpp
  config/control_loop_keys.cpp
  config/archi_config.cpp
  config/dextar_config.cpp
  config/resource_paths.cpp
  config/program_file.cpp
  config/text_file.cpp
  config/yaml_reader.cpp
)
add_library(nacelle::config ALIAS nacelle_config)
target_include_directories(nacelle_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_config PUBLIC nacelle::model nacelle::plant nacelle::program
                                     PRIVATE yaml-cpp nacelle_warnings)
target_compile_definitions(nacelle_config PRIVATE
  NACELLE_RESOURCE_DIR="${NACELLE_RESOURCE_DIR}")

# The shared-memory link: used by nacelle-rt, the GUI, nacelle-ctl and the tests.
add_library(nacelle_link
  link/segment.cpp
  link/link_client.cpp
  link/link_names.cpp
  link/name_lock.cpp
  link/segment_guard.cpp
  link/channel_list.cpp
)
add_library(nacelle::link ALIAS nacelle_link)
target_include_directories(nacelle_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_link PRIVATE nacelle_warnings)

# The RT process's machine: state machine, supervisor, drives, the loop, and the robot modules
# its hosts (nacelle-rt, the HAL component) look robots up in.
add_library(nacelle_rt
  machine/machine_base.cpp
  machine/archi_machine.cpp
  machine/strategy_comparison.cpp
  machine/dextar_machine.cpp
  loop/rt_setup.cpp
  host/archi_module.cpp
  host/dextar_module.cpp
  host/robot_registry.cpp
  host/start_numbers.cpp
)
add_library(nacelle::rt ALIAS nacelle_rt)
target_include_directories(nacelle_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_rt PUBLIC nacelle::model nacelle::config nacelle::link
                                 PRIVATE nacelle_warnings)
