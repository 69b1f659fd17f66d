# The math and models of Nacelle. Links Eigen only: no Qt, no IO, no logging.
add_library(nacelle_core
  robots/archi/archi_kinematics.cpp
  robots/archi/archi_forward_kinematics.cpp
  robots/archi/archi_workspace.cpp
  distribution/drive_statics.cpp
  distribution/strategy.cpp
  distribution/two_arm_like.cpp
  distribution/min_euclidean_norm.cpp
  distribution/min_infinity_norm.cpp
)
add_library(nacelle::core ALIAS nacelle_core)
target_include_directories(nacelle_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_core PUBLIC Eigen3::Eigen PRIVATE nacelle_warnings)
# Lets a test switch Eigen's allocation guard on around a control step; costs one branch per
# Eigen heap allocation, and a control step makes none.
target_compile_definitions(nacelle_core PUBLIC EIGEN_RUNTIME_NO_MALLOC)
