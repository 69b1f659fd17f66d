# SPDX-License-Identifier: GPL-3.0-or-later
# The math and models of Nacelle, in the layers cmake/check_layers.cmake writes down: Eigen
# only, no Qt, no IO, no logging. Each layer is a library that links only the layers it may use,
# so that the RT process links the model, the plant it simulates and the programs, never the
# experiments.

# What every layer's code shares: the include root, Eigen, the allocation guard and -O3.
add_library(nacelle_core_flags INTERFACE)
target_include_directories(nacelle_core_flags INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_core_flags INTERFACE Eigen3::Eigen)
# Lets a test switch Eigen's allocation guard on around a control step; costs one branch per
# Eigen heap allocation, and a control step makes none.
target_compile_definitions(nacelle_core_flags INTERFACE EIGEN_RUNTIME_NO_MALLOC)

function(nacelle_core_layer name)
  cmake_parse_arguments(LAYER "" "" "SOURCES;USES" ${ARGN})
  add_library(nacelle_${name} STATIC ${LAYER_SOURCES})
  add_library(nacelle::${name} ALIAS nacelle_${name})
  target_link_libraries(nacelle_${name} PUBLIC nacelle_core_flags ${LAYER_USES}
                                        PRIVATE nacelle_warnings)
  # The plant and controller run thousands of times per simulated second; -O3 and no errno
  # from sqrt (its argument is checked first everywhere) are measurably faster there.
  target_compile_options(nacelle_${name} PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3 -fno-math-errno>)
endfunction()

# The model and the math: kinematics, dynamics, force distribution, controllers, trajectories.
nacelle_core_layer(model SOURCES
  robots/archi/archi_kinematics.cpp
  robots/archi/archi_forward_kinematics.cpp
  robots/archi/archi_workspace.cpp
  robots/archi/archi_dynamics.cpp
  robots/five_bar/five_bar_kinematics.cpp
  linear_algebra/dense_decompositions.cpp
  control/archi_controller.cpp
  control/five_bar_controller.cpp
  trajectory/motion_profile.cpp
  trajectory/cartesian_move.cpp
  trajectory/excitation.cpp
  trajectory/move_check.cpp
  trajectory/five_bar_move_check.cpp
  trajectory/stop_generator.cpp
  trajectory/crossing_trajectory.cpp
  distribution/drive_statics.cpp
  distribution/strategy.cpp
  distribution/two_arm_like.cpp
  distribution/min_euclidean_norm.cpp
  distribution/min_infinity_norm.cpp
)
# An object of its own, so that only the programs running a fit link the decompositions.
set_source_files_properties(linear_algebra/dense_decompositions.cpp PROPERTIES
                            SKIP_UNITY_BUILD_INCLUSION ON)
# The simulated robots (the truth the controller never reads).
nacelle_core_layer(plant USES nacelle::model SOURCES
  plant/archi_plant.cpp
  plant/five_bar_plant.cpp
)
# Trajectory programs and their previews.
nacelle_core_layer(program USES nacelle::model SOURCES
  program/program.cpp
  program/program_preview.cpp
  program/dextar_program_preview.cpp
)
# Self-calibration from the loop closure: offline least squares over recorded drive readings.
nacelle_core_layer(calibration USES nacelle::model SOURCES
  calibration/archi_self_calibration.cpp
  calibration/archi_calibration_poses.cpp
)
# Identification: a robot's dynamic parameters from a recorded run, and the run's excitation
# (offline: it allocates). The model only: it fits the model, and knows nothing of the plant.
nacelle_core_layer(identification USES nacelle::model SOURCES
  identification/archi_parameters.cpp
  identification/archi_regressor.cpp
  identification/zero_phase_derivatives.cpp
  identification/base_least_squares.cpp
  identification/archi_identification.cpp
  identification/archi_excitation.cpp
  identification/fourier_series.cpp
  identification/five_bar_parameters.cpp
  identification/five_bar_regressor.cpp
  identification/five_bar_identification.cpp
  identification/five_bar_excitation.cpp
)
# The excitation's optimiser.
find_package(NLopt 2.7 REQUIRED)
target_link_libraries(nacelle_identification PRIVATE NLopt::nlopt)

# Whole simulated experiments: the controller against the plant, for nacelle-sim and studies.
nacelle_core_layer(experiment USES nacelle::model nacelle::plant nacelle::program
                              nacelle::identification SOURCES
  experiment/archi_move_experiment.cpp
  experiment/dextar_crossing_experiment.cpp
  experiment/dextar_program_experiment.cpp
  experiment/archi_calibration_run.cpp
  experiment/archi_identification_run.cpp
  experiment/dextar_identification_run.cpp
  experiment/sweep_design.cpp
  experiment/study_engine.cpp
)

# All of it, for the programs and tests that use every layer.
add_library(nacelle_core INTERFACE)
add_library(nacelle::core ALIAS nacelle_core)
target_link_libraries(nacelle_core INTERFACE nacelle::model nacelle::plant nacelle::program
                                             nacelle::experiment nacelle::identification)
