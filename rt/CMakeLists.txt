# IO around the core: robot configuration files (and, later, the RT loop and its link).
find_package(yaml-cpp REQUIRED)

add_library(nacelle_config
  config/config_value.cpp
  config/archi_config.cpp
  config/resource_paths.cpp
)
add_library(nacelle::config ALIAS nacelle_config)
target_include_directories(nacelle_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_config PUBLIC nacelle::core PRIVATE yaml-cpp nacelle_warnings)
target_compile_definitions(nacelle_config PRIVATE
  NACELLE_RESOURCE_DIR="${NACELLE_RESOURCE_DIR}")
