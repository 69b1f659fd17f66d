# SPDX-License-Identifier: GPL-3.0-or-later
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)

# How the command-line tools print a program's preview (nacelle-sim, nacelle-ctl).
add_library(nacelle_program_report STATIC common/program_report.cpp)
target_include_directories(nacelle_program_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_program_report PUBLIC nacelle::program nlohmann_json::nlohmann_json
                                             PRIVATE nacelle_warnings)

# An identification from design to files (nacelle-sim identify on the simulated plant,
# nacelle-ctl identify through a running machine).
add_library(nacelle_identify STATIC common/identification_output.cpp
                                    common/identification_pipeline.cpp
                                    common/machine_excitation.cpp
                                    common/excitation_file.cpp)
target_include_directories(nacelle_identify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_identify PUBLIC nacelle::identification nacelle::plant nacelle::config
                                              nacelle::link
                                       PRIVATE yaml-cpp nlohmann_json::nlohmann_json
                                               nacelle_warnings)

# The study engine (a study file's cells, their rows and summary): a library of its own so the
# benchmarks can measure a cell through it against the bare experiment.
add_library(nacelle_study STATIC sim/number_list.cpp sim/study_file.cpp sim/study_engine.cpp
                                 sim/study_results.cpp)
target_include_directories(nacelle_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_study PUBLIC nacelle::core nacelle::config
                                    PRIVATE nlohmann_json::nlohmann_json nacelle_warnings)

# The build's identity (version + git commit), rewritten at every build when it changes: a
# study's results record it, and are reused only by the build that wrote them.
add_custom_target(nacelle_build_id_file
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/build_id.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/write_build_id.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_id.cpp
  COMMENT "Build identity for study results")
add_library(nacelle_build_id STATIC ${CMAKE_CURRENT_BINARY_DIR}/build_id.cpp)
target_include_directories(nacelle_build_id PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(nacelle_build_id nacelle_build_id_file)

# nacelle-sim: the headless command line. Its commands live beside its main; the math they
# print comes from nacelle::core.
add_executable(nacelle-sim
  sim/main.cpp
  sim/archi_commands.cpp
  sim/robot_options.cpp
  sim/run_commands.cpp
  sim/move_csv.cpp
  sim/output_options.cpp
  sim/dextar_commands.cpp
  sim/program_options.cpp
  sim/program_output.cpp
  sim/archi_program_commands.cpp
  sim/dextar_program_commands.cpp
  sim/program_commands.cpp
  sim/study_commands.cpp
  sim/study_reuse.cpp
  sim/folder_lock.cpp
  sim/calibrate_commands.cpp
  sim/identify_commands.cpp
  sim/dextar_identify.cpp
  sim/identify_steps.cpp
)
target_include_directories(nacelle-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# One batch for each command-line program: every batch of eight instantiated the same CLI11,
# json and Eigen templates again (nacelle-sim's three took 62 s, one takes 37 s).
set_target_properties(nacelle-sim PROPERTIES UNITY_BUILD_BATCH_SIZE 0)
target_link_libraries(nacelle-sim PRIVATE nacelle::core nacelle::calibration nacelle::config
                                          nacelle::figures CLI11::CLI11
                                          nacelle_program_report nacelle_study nacelle_identify
                                          nacelle_build_id nlohmann_json::nlohmann_json yaml-cpp
                                          nacelle_warnings)

find_package(spdlog REQUIRED)

# nacelle-rt: the real-time control process. Its program is a library, so that a program
# hosting another robot module (the tests' third robot) is that module and one main().
add_library(nacelle_rt_host STATIC rt/rt_host.cpp rt/drive_backend.cpp)
target_include_directories(nacelle_rt_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_rt_host PUBLIC nacelle::rt
                                      PRIVATE spdlog::spdlog CLI11::CLI11
                                              nlohmann_json::nlohmann_json nacelle_warnings)
add_executable(nacelle-rt rt/main.cpp)
target_link_libraries(nacelle-rt PRIVATE nacelle_rt_host nacelle_warnings)
foreach(program nacelle-sim nacelle_rt_host)
  target_compile_definitions(${program} PRIVATE NACELLE_VERSION="${PROJECT_VERSION}")
endforeach()

# nacelle-ctl: command-line client of a running nacelle-rt. One file per command group beside
# its main, like nacelle-sim's.
add_executable(nacelle-ctl
  ctl/main.cpp
  ctl/arguments.cpp
  ctl/link_requests.cpp
  ctl/output.cpp
  ctl/status_commands.cpp
  ctl/machine_commands.cpp
  ctl/motion_commands.cpp
  ctl/settings_commands.cpp
  ctl/compare_command.cpp
  ctl/calibrate_command.cpp
  ctl/identify_command.cpp
  ctl/program_command.cpp
)
target_include_directories(nacelle-ctl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(nacelle-ctl PROPERTIES UNITY_BUILD_BATCH_SIZE 0)  # as nacelle-sim
target_link_libraries(nacelle-ctl PRIVATE nacelle::link nacelle::model nacelle::config
                                          nacelle::calibration nacelle_identify
                                          nacelle_program_report CLI11::CLI11
                                          nlohmann_json::nlohmann_json nacelle_warnings)
target_compile_definitions(nacelle-ctl PRIVATE NACELLE_VERSION="${PROJECT_VERSION}")

# nacelle: the operator GUI.
add_executable(nacelle gui/main.cpp gui/cpu_placement.cpp)
target_link_libraries(nacelle PRIVATE nacelle::ui nacelle::config nacelle_warnings)
target_compile_definitions(nacelle PRIVATE NACELLE_VERSION="${PROJECT_VERSION}")

# LinuxCNC HAL: the nacelle and nacelle_sim_robot components, and nacelle-hal.
add_subdirectory(hal)
