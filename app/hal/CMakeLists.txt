# SPDX-License-Identifier: GPL-3.0-or-later
# Nacelle's LinuxCNC HAL realtime components (Debian 12: linuxcnc-uspace-dev), built when HAL's
# headers are there. CMake builds them as halcompile would: HAL's defines and floating-point
# flags, hal.h as a system header, and a version script that exports only what rtapi_app looks
# up. rtapi_app loads a module only by name from LinuxCNC's module folder: nacelle-hal links
# these there from a build tree; an install puts them there.
find_path(LINUXCNC_HAL_INCLUDE_DIR hal.h PATHS /usr/include/linuxcnc NO_DEFAULT_PATH)
if(NOT LINUXCNC_HAL_INCLUDE_DIR)
  message(STATUS "LinuxCNC HAL headers not found (linuxcnc-uspace-dev): no HAL components")
  return()
endif()
set(NACELLE_HAL_MODULE_DIR /usr/lib/linuxcnc/modules CACHE PATH "LinuxCNC's module folder")
include(GNUInstallDirs)

function(nacelle_hal_component target module source)
  add_library(${target} MODULE ${source})
  # halcmd finds a module by its component's name: the file is <module>.so.
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${module}
                        LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/component.ver)
  target_compile_definitions(${target} PRIVATE USPACE RTAPI realtime __MODULE__ SIM)
  target_compile_options(${target} PRIVATE -fno-fast-math -mieee-fp
                                           -fno-unsafe-math-optimizations)
  target_include_directories(${target} SYSTEM PRIVATE ${LINUXCNC_HAL_INCLUDE_DIR})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/app)
  target_link_options(${target} PRIVATE -Wl,-Bsymbolic
                      -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/component.ver)
  target_link_libraries(${target} PRIVATE nacelle::rt nacelle_warnings)
endfunction()

nacelle_hal_component(nacelle_hal_component nacelle nacelle_component.cpp)
nacelle_hal_component(nacelle_hal_sim_robot nacelle_sim_robot sim_robot_component.cpp)

# nacelle-hal: runs a .hal file with these components (from this build tree or an install).
add_executable(nacelle-hal nacelle_hal.cpp)
target_link_libraries(nacelle-hal PRIVATE nacelle::link CLI11::CLI11 nacelle_warnings)
target_include_directories(nacelle-hal PRIVATE ${PROJECT_SOURCE_DIR}/core  # licence.hpp
                                               ${PROJECT_SOURCE_DIR}/app)  # common/
target_compile_definitions(nacelle-hal PRIVATE NACELLE_VERSION="${PROJECT_VERSION}"
                           NACELLE_HAL_MODULE_DIR="${NACELLE_HAL_MODULE_DIR}"
                           NACELLE_HAL_BUILD_DIR="$<TARGET_FILE_DIR:nacelle_hal_component>")
add_dependencies(nacelle-hal nacelle_hal_component nacelle_hal_sim_robot)

# Installed: the components where rtapi_app looks (whatever the prefix), the .hal files beside
# the robot configs.
install(TARGETS nacelle_hal_component nacelle_hal_sim_robot
        LIBRARY DESTINATION ${NACELLE_HAL_MODULE_DIR})
install(TARGETS nacelle-hal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/hal DESTINATION ${CMAKE_INSTALL_DATADIR}/nacelle)
