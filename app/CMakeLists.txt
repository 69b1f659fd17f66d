find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# nacelle-sim: the headless command line. Its commands live beside its main; the math they
# print comes from nacelle::core.
add_executable(nacelle-sim
  sim/main.cpp
  sim/number_list.cpp
  sim/archi_commands.cpp
  sim/robot_options.cpp
  sim/run_commands.cpp
  sim/move_csv.cpp
)
target_include_directories(nacelle-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle-sim PRIVATE nacelle::core nacelle::config nacelle::ui CLI11::CLI11
                                          nlohmann_json::nlohmann_json nacelle_warnings)
