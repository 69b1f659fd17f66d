# SPDX-License-Identifier: GPL-3.0-or-later
# The arrows between Nacelle's layers, written down once and checked on every configure: each
# source file of a layer may include only the folders its layer may use. A wrong include
# fails the configure naming the file, the include and what its layer may use.
#
# Run by the top CMakeLists.txt, or alone (the test does, on a tree with a wrong arrow):
#   cmake -DNACELLE_SOURCE_DIR=DIR -P cmake/check_layers.cmake

# Each layer: the folders it is made of (relative to the source root), and the include
# prefixes (first folder of an #include "...") its files may use, beyond their own layer's.
# core/ is included as core/'s folders ("robots/...", "plant/..."), rt/ as rt's, ui/ as ui's.
cmake_policy(VERSION 3.25)
set(NACELLE_LAYERS model plant program calibration identification experiment link telemetry config
    drives loop machine host common ui app)
set(layer_model_dirs core/units core/robots core/distribution core/control core/trajectory
    core/linear_algebra)
set(layer_model_uses)
set(layer_plant_dirs core/plant)
set(layer_plant_uses model)
set(layer_program_dirs core/program)
set(layer_program_uses model)
set(layer_experiment_dirs core/experiment)
set(layer_experiment_uses model plant program identification)
set(layer_calibration_dirs core/calibration)
set(layer_calibration_uses model)
set(layer_identification_dirs core/identification)
set(layer_identification_uses model)
set(layer_link_dirs rt/link)
set(layer_link_uses)
# Each robot's telemetry record and the channels it is published as, for its machine (which
# writes them) and its clients (which read them back by name): robot code the wire never knows.
set(layer_telemetry_dirs rt/telemetry)
set(layer_telemetry_uses link)
set(layer_config_dirs rt/config)
set(layer_config_uses model plant program)
set(layer_drives_dirs rt/drives)
set(layer_drives_uses model plant link)
set(layer_loop_dirs rt/loop)
set(layer_loop_uses link)
set(layer_machine_dirs rt/machine)
set(layer_machine_uses model config drives link telemetry)
# The robot modules and their registry: a robot's configuration, drives and machine, for the
# hosts (nacelle-rt, the HAL component), which name no robot.
set(layer_host_dirs rt/host)
set(layer_host_uses model plant config drives link telemetry machine)
# What the command-line tools and the console share: a program's report, an identification from
# its recordings to its files.
set(layer_common_dirs app/common)
set(layer_common_uses model plant program identification config link telemetry)
set(layer_ui_dirs ui/connection ui/model ui/panels ui/plots ui/view ui/widgets ui/window)
set(layer_ui_uses model program experiment identification config link telemetry common)
set(layer_app_dirs app)
set(layer_app_uses model plant program experiment calibration identification link telemetry
    config drives loop machine host common ui)

function(nacelle_check_layers source_dir)
  # Which layer an include prefix ("plant" of "plant/archi_plant.hpp") belongs to.
  foreach(layer IN LISTS NACELLE_LAYERS)
    foreach(dir IN LISTS layer_${layer}_dirs)
      get_filename_component(prefix ${dir} NAME)
      set(owner_${prefix} ${layer})
    endforeach()
  endforeach()
  set(problems "")
  foreach(layer IN LISTS NACELLE_LAYERS)
    set(allowed ${layer} ${layer_${layer}_uses})
    foreach(dir IN LISTS layer_${layer}_dirs)
      file(GLOB_RECURSE files ${source_dir}/${dir}/*.cpp ${source_dir}/${dir}/*.hpp)
      foreach(file IN LISTS files)
        file(STRINGS ${file} includes REGEX "^#include \"[a-z_0-9]+/")
        foreach(line IN LISTS includes)
          string(REGEX REPLACE "^#include \"([a-z_0-9]+)/.*$" "\\1" prefix "${line}")
          if(NOT DEFINED owner_${prefix})
            continue()  # not a layer's folder (a subfolder of the file's own, say)
          endif()
          set(used ${owner_${prefix}})
          if(NOT used IN_LIST allowed)
            file(RELATIVE_PATH shown ${source_dir} ${file})
            string(REPLACE ";" ", " may "${allowed}")
            string(APPEND problems
                   "  ${shown}: ${line} (layer ${layer} -> ${used}; ${layer} may use ${may})\n")
          endif()
        endforeach()
      endforeach()
    endforeach()
  endforeach()
  if(problems)
    message(FATAL_ERROR "Nacelle's layers: includes against the allowed arrows "
                        "(cmake/check_layers.cmake):\n${problems}")
  endif()
endfunction()

if(CMAKE_SCRIPT_MODE_FILE AND NOT CMAKE_PARENT_LIST_FILE)
  nacelle_check_layers(${NACELLE_SOURCE_DIR})
  message(STATUS "Nacelle's layers: every include follows the allowed arrows")
endif()
