# SPDX-License-Identifier: GPL-3.0-or-later
# The math and models of Nacelle. Links Eigen only: no Qt, no IO, no logging.
add_library(nacelle_core
  robots/archi/archi_kinematics.cpp
  robots/archi/archi_forward_kinematics.cpp
  robots/archi/archi_workspace.cpp
  robots/archi/archi_dynamics.cpp
  robots/five_bar/five_bar_kinematics.cpp
  plant/archi_plant.cpp
  plant/five_bar_plant.cpp
  control/archi_controller.cpp
  control/five_bar_controller.cpp
  trajectory/motion_profile.cpp
  trajectory/cartesian_move.cpp
  trajectory/move_check.cpp
  trajectory/five_bar_move_check.cpp
  program/program.cpp
  program/program_preview.cpp
  program/dextar_program_preview.cpp
  trajectory/stop_generator.cpp
  trajectory/crossing_trajectory.cpp
  experiment/archi_move_experiment.cpp
  experiment/dextar_crossing_experiment.cpp
  experiment/dextar_program_experiment.cpp
  distribution/drive_statics.cpp
  distribution/strategy.cpp
  distribution/two_arm_like.cpp
  distribution/min_euclidean_norm.cpp
  distribution/min_infinity_norm.cpp
)
add_library(nacelle::core ALIAS nacelle_core)
target_include_directories(nacelle_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_core PUBLIC Eigen3::Eigen PRIVATE nacelle_warnings)
# The plant and controller run thousands of times per simulated second; -O3 and no errno from
# sqrt (its argument is checked first everywhere) are measurably faster there.
target_compile_options(nacelle_core PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3 -fno-math-errno>)
# Lets a test switch Eigen's allocation guard on around a control step; costs one branch per
# Eigen heap allocation, and a control step makes none.
target_compile_definitions(nacelle_core PUBLIC EIGEN_RUNTIME_NO_MALLOC)
