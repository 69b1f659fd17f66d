# SPDX-License-Identifier: GPL-3.0-or-later
# Install rules and the Debian package: `cmake --install build/default [--prefix P]` and
# `cpack -G DEB` from the build folder. The programs find share/nacelle beside their bin/
# (config/resource_paths), so a staged or relocated install works as well as /usr.
include(GNUInstallDirs)

install(TARGETS nacelle nacelle-rt nacelle-ctl nacelle-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/robots ${PROJECT_SOURCE_DIR}/resources/programs
        DESTINATION ${CMAKE_INSTALL_DATADIR}/nacelle)
install(FILES ${PROJECT_SOURCE_DIR}/resources/desktop/nacelle.desktop
        DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/nacelle.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE
              ${PROJECT_SOURCE_DIR}/resources/system/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
# Real time without root, and nacelle-rt as a service: system paths whatever the prefix (a
# DESTDIR install puts them under DESTDIR).
install(FILES ${PROJECT_SOURCE_DIR}/resources/system/99-nacelle-realtime.conf
        DESTINATION /etc/security/limits.d)
install(FILES ${PROJECT_SOURCE_DIR}/resources/system/nacelle-rt@.service
        DESTINATION /lib/systemd/system)

# Man pages from each program's --help and --version, at build time.
find_program(HELP2MAN help2man)
if(HELP2MAN)
  set(nacelle_man_pages)
  set(summary_nacelle "operator console for the ARCHI and DexTAR parallel robots")
  set(summary_nacelle-rt "real-time control process of Nacelle: drives, safety, shared-memory link")
  set(summary_nacelle-ctl "command-line client of a running nacelle-rt")
  set(summary_nacelle-sim "headless experiments and scripting on Nacelle's simulated robots")
  set(summary_nacelle-hal "runs Nacelle's machine in LinuxCNC's HAL, its drives on HAL pins")
  set(man_programs nacelle nacelle-rt nacelle-ctl nacelle-sim)
  if(TARGET nacelle-hal)
    list(APPEND man_programs nacelle-hal)
  endif()
  foreach(program ${man_programs})
    set(page ${CMAKE_CURRENT_BINARY_DIR}/man/${program}.1)
    add_custom_command(
      OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/man
      # The console is a Qt program: its --help needs no display.
      COMMAND ${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen
              ${HELP2MAN} --no-info --section 1
              --name "${summary_${program}}"
              --output ${page} $<TARGET_FILE:${program}>
      DEPENDS ${program}
      COMMENT "man page of ${program}"
      VERBATIM)
    list(APPEND nacelle_man_pages ${page})
  endforeach()
  add_custom_target(nacelle_man_pages ALL DEPENDS ${nacelle_man_pages})
  install(FILES ${nacelle_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no man pages (./.ci/install-deps installs it)")
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME nacelle)
set(CPACK_PACKAGE_VENDOR "Nacelle")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGE_CONTACT "Nacelle developers <nacelle@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "operator console and real-time controller for over-actuated parallel robots")
set(CPACK_PACKAGE_DESCRIPTION
    "Nacelle drives the ARCHI (4 drives, 3 dof) and DexTAR (five-bar) robots: nacelle, the Qt "
    "operator console; nacelle-rt, the real-time control process; nacelle-ctl, its command-line "
    "client; nacelle-sim, headless experiments; nacelle-hal and the nacelle HAL component, the "
    "machine in LinuxCNC's HAL with its drives on HAL pins.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The runtime libraries (Qt 6, QCustomPlot, yaml-cpp, spdlog, fmt …) from what the programs link.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)  # the build keeps -g; the package need not carry 170 MB of it
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "qt6-qpa-plugins")
# The HAL components and nacelle-hal need LinuxCNC's rtapi_app; the rest does not.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "linuxcnc-uspace")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/resources/system/postinst)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
