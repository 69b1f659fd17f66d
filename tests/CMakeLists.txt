# SPDX-License-Identifier: GPL-3.0-or-later
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
# GLPK is the exact LP the min-inf solver is checked and benchmarked against: tests only.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)

include(GoogleTest)

# The tests carry no debug info: a tenth of their compile time (CI builds some 60 test
# executables on 2 cores, near its 10 minutes), and a failure is read from its message. A test
# to step through is built with -DCMAKE_BUILD_TYPE=Debug.
add_compile_options(-g0)

add_library(nacelle_test_support STATIC
  support/test_robot.cpp
  support/lp_min_infinity_norm.cpp
)
target_include_directories(nacelle_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                       ${GLPK_INCLUDE_DIR})
target_link_libraries(nacelle_test_support PUBLIC nacelle::core nacelle::config ${GLPK_LIBRARY}
                                           PRIVATE nacelle_warnings)

# GoogleTest, Eigen and the standard headers, precompiled once and reused by every test (a
# third of a small test's compile was parsing them; CI builds ~50 test executables).
option(NACELLE_TEST_PCH "Precompile the headers every test includes" ON)
if(NACELLE_TEST_PCH)
  add_executable(nacelle_test_pch support/pch_anchor.cpp)
  target_link_libraries(nacelle_test_pch PRIVATE nacelle_test_support GTest::gtest nacelle_warnings)
  target_precompile_headers(nacelle_test_pch PRIVATE support/test_pch.hpp)
endif()

function(nacelle_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE nacelle_test_support GTest::gtest_main nacelle_warnings)
  if(NACELLE_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM nacelle_test_pch)
  endif()
  # No test writes the operator's home (the console started by console_life_test saves its
  # layout there): a home in the build folder.
  # Labelled by its folder (unit, rt, integration, cli): `ctest -L unit`, or the fast preset.
  list(GET ARGN 0 first_source)
  get_filename_component(folder ${first_source} DIRECTORY)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder} ENVIRONMENT
                       "HOME=${CMAKE_BINARY_DIR}/test-home;XDG_CONFIG_HOME=${CMAKE_BINARY_DIR}/test-home/.config")
endfunction()

# Test files of one subject share an executable: each executable costs CI a link and a test
# discovery run (about a second each on its 2 cores), and its files share one unity batch.
nacelle_unit_test(geometry_test unit/archi_kinematics_test.cpp unit/archi_forward_kinematics_test.cpp
                  unit/nearby_angle_test.cpp unit/archi_workspace_test.cpp
                  unit/five_bar_kinematics_test.cpp)
# The drive forces' distribution by strategy and the figures they are compared by.
nacelle_unit_test(distribution_test unit/two_arm_like_test.cpp unit/min_euclidean_norm_test.cpp
                  unit/min_infinity_norm_test.cpp unit/force_figures_test.cpp)
nacelle_unit_test(timing_histogram_test unit/timing_histogram_test.cpp)
target_link_libraries(timing_histogram_test PRIVATE nacelle::rt)
# Alone: it replaces operator new for its whole executable.
nacelle_unit_test(no_allocation_test unit/no_allocation_test.cpp)
target_link_libraries(no_allocation_test PRIVATE nacelle::rt)
# Robot configurations and programs as files: loaders, ranges, seeded mutation corpora (issue 24).
nacelle_unit_test(config_test unit/archi_config_test.cpp unit/text_file_test.cpp
                  unit/config_fuzz_test.cpp unit/config_ranges_test.cpp unit/dextar_config_test.cpp
                  unit/program_file_test.cpp)
# Their files define helpers of the same names: each compiled alone (still one link).
set_target_properties(config_test PROPERTIES UNITY_BUILD OFF)
nacelle_unit_test(link_test unit/segment_text_test.cpp unit/ring_scribble_test.cpp)
target_link_libraries(link_test PRIVATE nacelle::link)
nacelle_unit_test(dynamics_test unit/archi_dynamics_test.cpp unit/archi_plant_test.cpp
                  unit/five_bar_plant_test.cpp unit/five_bar_compliance_test.cpp)
set_target_properties(dynamics_test PROPERTIES UNITY_BUILD OFF)
nacelle_unit_test(identification_test unit/archi_identification_test.cpp
                  unit/archi_excitation_test.cpp unit/five_bar_identification_test.cpp
                  unit/archi_self_calibration_test.cpp)
target_link_libraries(identification_test PRIVATE nacelle::calibration)
set_target_properties(identification_test PROPERTIES UNITY_BUILD OFF)
nacelle_unit_test(trajectory_test unit/motion_profile_test.cpp unit/move_check_test.cpp
                  unit/crossing_trajectory_test.cpp unit/program_preview_test.cpp)
nacelle_unit_test(controller_test unit/archi_controller_test.cpp unit/five_bar_controller_test.cpp
                  unit/dextar_crossing_test.cpp)

# nacelle-rt's machine on virtual time: both robots', its parts, every config value at its
# range ends starting a machine that commands can leave (issue 24).
nacelle_unit_test(machine_test rt/archi_machine_test.cpp rt/excitation_machine_test.cpp
                  rt/telemetry_channels_test.cpp rt/strategy_comparison_test.cpp
                  rt/archi_safety_test.cpp rt/amplifier_handshake_test.cpp
                  rt/commissioning_test.cpp rt/machine_clock_test.cpp rt/pin_drives_test.cpp
                  rt/config_extremes_test.cpp rt/dextar_machine_test.cpp)
target_link_libraries(machine_test PRIVATE nacelle::rt nacelle::link)

# The command line, run as a user runs it.
nacelle_unit_test(nacelle_sim_cli_test cli/nacelle_sim_cli_test.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(nacelle_sim_cli_test PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(nacelle_sim_cli_test PRIVATE
  NACELLE_SIM_PATH="$<TARGET_FILE:nacelle-sim>" NACELLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(nacelle_sim_cli_test nacelle-sim)

# nacelle-sim identify (issue 35): the report's contract and the exit codes.
nacelle_unit_test(nacelle_sim_identify_test cli/nacelle_sim_identify_test.cpp)
target_link_libraries(nacelle_sim_identify_test PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(nacelle_sim_identify_test PRIVATE
  NACELLE_SIM_PATH="$<TARGET_FILE:nacelle-sim>" NACELLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(nacelle_sim_identify_test nacelle-sim)

# Studies (issue 25): threads, shards, interruptions and resumes give the same bytes.
nacelle_unit_test(nacelle_sim_study_test cli/nacelle_sim_study_test.cpp)
target_link_libraries(nacelle_sim_study_test PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(nacelle_sim_study_test PRIVATE NACELLE_SIM_PATH="$<TARGET_FILE:nacelle-sim>"
                                                   NACELLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(nacelle_sim_study_test nacelle-sim)

# Mutated configs, programs and random command lines through the real programs (issue 24).
nacelle_unit_test(cli_fuzz_test cli/cli_fuzz_test.cpp)
target_compile_definitions(cli_fuzz_test PRIVATE NACELLE_SIM_PATH="$<TARGET_FILE:nacelle-sim>"
                                                 NACELLE_RT_PATH="$<TARGET_FILE:nacelle-rt>"
                                                 NACELLE_CTL_PATH="$<TARGET_FILE:nacelle-ctl>")
add_dependencies(cli_fuzz_test nacelle-sim nacelle-rt nacelle-ctl)

# nacelle-rt as a process, with real clients: nacelle-rt and nacelle-ctl built first, their
# paths given to the test.
function(nacelle_rt_test name)
  nacelle_unit_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE nacelle::link)
  target_compile_definitions(${name} PRIVATE NACELLE_RT_PATH="$<TARGET_FILE:nacelle-rt>"
                                             NACELLE_CTL_PATH="$<TARGET_FILE:nacelle-ctl>")
  add_dependencies(${name} nacelle-rt nacelle-ctl)
endfunction()
nacelle_rt_test(rt_process_test integration/rt_process_test.cpp)
target_link_libraries(rt_process_test PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(rt_process_test PRIVATE NACELLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nacelle_rt_test(rt_safety_test integration/rt_safety_test.cpp)
target_compile_definitions(rt_safety_test PRIVATE NACELLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nacelle_rt_test(rt_clients_test integration/rt_clients_test.cpp)
nacelle_rt_test(rt_hostile_test integration/rt_hostile_test.cpp)
nacelle_rt_test(rt_hostile_file_test integration/rt_hostile_file_test.cpp)
# nacelle-ctl calibrate and identify through a running machine: one executable.
nacelle_rt_test(calibrate_ctl_test integration/calibrate_ctl_test.cpp
                                   integration/identify_ctl_test.cpp)
target_link_libraries(calibrate_ctl_test PRIVATE nacelle::config nlohmann_json::nlohmann_json)
target_compile_definitions(calibrate_ctl_test PRIVATE NACELLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      NACELLE_SIM_PATH="$<TARGET_FILE:nacelle-sim>")
add_dependencies(calibrate_ctl_test nacelle-sim)
nacelle_unit_test(program_ctl_test integration/program_ctl_test.cpp)
target_link_libraries(program_ctl_test PRIVATE nacelle::link nlohmann_json::nlohmann_json)
target_compile_definitions(program_ctl_test PRIVATE NACELLE_RT_PATH="$<TARGET_FILE:nacelle-rt>"
                                                    NACELLE_CTL_PATH="$<TARGET_FILE:nacelle-ctl>"
                                                    NACELLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(program_ctl_test nacelle-rt nacelle-ctl)
nacelle_unit_test(dextar_rt_test integration/dextar_rt_test.cpp)
target_link_libraries(dextar_rt_test PRIVATE nacelle::link)
target_compile_definitions(dextar_rt_test PRIVATE NACELLE_RT_PATH="$<TARGET_FILE:nacelle-rt>")
add_dependencies(dextar_rt_test nacelle-rt)

# Nacelle's machine in LinuxCNC's HAL with a real rtapi_app (one HAL per machine: one at a
# time), when the HAL components are built.
if(TARGET nacelle-hal)
  add_executable(hal_machine_test hal/hal_machine_test.cpp)
  target_link_libraries(hal_machine_test PRIVATE nacelle_test_support nacelle::link nacelle::rt
                                                 nlohmann_json::nlohmann_json GTest::gtest_main
                                                 nacelle_warnings)
  target_compile_definitions(hal_machine_test PRIVATE
    NACELLE_HAL_PATH="$<TARGET_FILE:nacelle-hal>" NACELLE_RT_PATH="$<TARGET_FILE:nacelle-rt>"
    NACELLE_CTL_PATH="$<TARGET_FILE:nacelle-ctl>" NACELLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(hal_machine_test nacelle-hal nacelle-rt nacelle-ctl)
  gtest_discover_tests(hal_machine_test DISCOVERY_TIMEOUT 60
                       PROPERTIES RESOURCE_LOCK linuxcnc-hal TIMEOUT 120 LABELS hal)
endif()

# The operator console, offscreen, against a real nacelle-rt: one main() for all of them
# (offscreen, a home of its own per process).
find_package(Qt6 REQUIRED COMPONENTS Widgets Test)
add_library(nacelle_offscreen_main STATIC support/offscreen_main.cpp)
target_link_libraries(nacelle_offscreen_main PUBLIC Qt6::Widgets GTest::gtest PRIVATE nacelle_warnings)
# The same on the two screens operators have: 1366 × 768 and 1920 × 1080 at 150 %.
add_library(nacelle_operator_screens_main STATIC support/offscreen_main.cpp)
target_link_libraries(nacelle_operator_screens_main PUBLIC Qt6::Widgets GTest::gtest
                                                    PRIVATE nacelle_warnings)
target_compile_definitions(nacelle_operator_screens_main PRIVATE NACELLE_OPERATOR_SCREENS)

if(NACELLE_TEST_PCH)
  add_executable(nacelle_console_test_pch support/pch_anchor.cpp)
  target_link_libraries(nacelle_console_test_pch PRIVATE nacelle::ui nacelle::config Qt6::Test
                                                         GTest::gtest nacelle_warnings)
  target_include_directories(nacelle_console_test_pch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_precompile_headers(nacelle_console_test_pch PRIVATE support/console_test_pch.hpp)
endif()

# nacelle_console_test(name [OPERATOR_SCREENS] sources...): OPERATOR_SCREENS for a test that
# lays the console out on each of the operators' screens.
function(nacelle_console_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "OPERATOR_SCREENS" "" "")
  set(main nacelle_offscreen_main)
  if(arg_OPERATOR_SCREENS)
    set(main nacelle_operator_screens_main)
  endif()
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE nacelle::ui nacelle::config Qt6::Test GTest::gtest
                                        ${main} nacelle_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(NACELLE_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM nacelle_console_test_pch)
  endif()
  target_compile_definitions(${name} PRIVATE NACELLE_RT_PATH="$<TARGET_FILE:nacelle-rt>"
                                             NACELLE_SCREENSHOT_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(${name} nacelle-rt)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ui ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endfunction()

# The console's tests share two executables (one per main: offscreen, and laid out on the
# operators' screens): each executable of them cost CI a Qt link and a discovery run.
#  main window, programs and identification (the right column's tabs), the live plots' data
#  model, decimation, layout, gestures and cost, jog release and E-STOP through menus and
#  pop-ups at 1366 × 768, every button keeping its place, the telemetry model against a real
#  nacelle-rt, the mechanism view's drawing and the comparison export.
nacelle_console_test(console_test ui/main_window_test.cpp ui/program_panel_test.cpp
                     ui/identify_panel_test.cpp ui/column_envelope_test.cpp ui/live_plot_test.cpp
                     ui/console_safety_test.cpp ui/console_layout_test.cpp
                     ui/telemetry_model_test.cpp ui/console_views_test.cpp)
target_compile_definitions(console_test PRIVATE NACELLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
#  On the operators' screens: an E-STOP that no menu, context menu or combo box's pop-up
#  covers; the console read at a glance (value axes with numbers, nothing over anything, texts
#  whole); a newly wired robot's bring-up (Home by reference pose, the direction check,
#  commissioning), where a window's place beside the E-STOP is what they see.
nacelle_console_test(console_screens_test OPERATOR_SCREENS ui/console_estop_reach_test.cpp
                     ui/console_readability_test.cpp ui/console_bringup_test.cpp)

# The console as a user ends it: signals to the nacelle program, its nacelle-rt's life.
nacelle_unit_test(console_life_test ui/console_life_test.cpp)
target_link_libraries(console_life_test PRIVATE nacelle::link)
target_compile_definitions(console_life_test PRIVATE NACELLE_RT_PATH="$<TARGET_FILE:nacelle-rt>"
                                                     NACELLE_GUI_PATH="$<TARGET_FILE:nacelle>")
add_dependencies(console_life_test nacelle nacelle-rt)

# The third robot: a module of its own, in its own folder; its test run by the RT host, moved
# by nacelle-ctl, plotted by the console, through the real programs (defined here: the console
# tests' precompiled header is this folder's).
add_subdirectory(robots/linear_axis)
nacelle_console_test(linear_axis_test robots/linear_axis/linear_axis_test.cpp)
target_compile_definitions(linear_axis_test PRIVATE
  NACELLE_CTL_PATH="$<TARGET_FILE:nacelle-ctl>"
  NACELLE_LINEAR_AXIS_RT_PATH="$<TARGET_FILE:nacelle-rt-linear-axis>"
  NACELLE_LINEAR_AXIS_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/robots/linear_axis/linear_axis.yaml")
add_dependencies(linear_axis_test nacelle-rt-linear-axis nacelle-ctl)

# The install and the Debian package, as an operator gets them (cmake --install, cpack).
add_test(NAME Install.AStagedInstallFindsItsConfigsAndRuns
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR})
add_test(NAME Install.TheDebianPackageHoldsProgramsConfigsEntryAndManPages
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/package_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(Install.AStagedInstallFindsItsConfigsAndRuns
                     Install.TheDebianPackageHoldsProgramsConfigsEntryAndManPages
                     PROPERTIES TIMEOUT 600 LABELS install)

# Not in the asan preset: it instruments everything already (and TSan cannot join ASan).
if(NOT NACELLE_SANITIZE)
  add_subdirectory(tsan)
  add_subdirectory(asan)
endif()

if(NACELLE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

add_test(NAME Layers.TheCheckPassesHereAndNamesAWrongArrow
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/layers/layer_check_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(Layers.TheCheckPassesHereAndNamesAWrongArrow PROPERTIES LABELS unit)

# The shipped Mesa board files use only names hostmot2(9), sserial(9) and hm2_eth(9) document,
# on the channels their config strings enable, and the nacelle component's pins: read from the
# installed man pages at test time (skipped without them). No HAL is loaded.
add_test(NAME BoardFiles.EveryHalNameIsDocumentedAndATypoIsCaught
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/hal/board_file_names_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(BoardFiles.EveryHalNameIsDocumentedAndATypoIsCaught PROPERTIES
                     SKIP_RETURN_CODE 77 LABELS unit)

add_test(NAME Licence.StatedInEverySourceFileAndEveryProgram
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/licence_check.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(Licence.StatedInEverySourceFileAndEveryProgram PROPERTIES LABELS unit)

# A study on a real single-node Slurm (started and stopped by the test; skipped without Slurm).
add_test(NAME Slurm.AStudyAsAJobArrayMergesToTheSingleRun
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_study_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR})
set_tests_properties(Slurm.AStudyAsAJobArrayMergesToTheSingleRun PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS cli RESOURCE_LOCK slurm)

# A study's sweep designs (grid, Latin hypercube, Sobol).
nacelle_unit_test(sweep_design_test unit/sweep_design_test.cpp)
