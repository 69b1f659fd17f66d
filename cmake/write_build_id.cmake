# SPDX-License-Identifier: GPL-3.0-or-later
# Writes OUTPUT, a C++ file defining nacelle::sim::buildId(): the version and the git commit
# the program was built from ("-dirty" with uncommitted changes, "unknown" outside git). Run
# at every build (a target with no output that CMake could call up to date), it rewrites the
# file only when the text changes, so that an unchanged tree recompiles nothing.
# A study's result folder records it: cells are reused only from a folder the same build wrote.
set(commit "unknown")
find_program(GIT git)
if(GIT AND EXISTS "${SOURCE_DIR}/.git")
  # safe.directory: root builds a clone another user owns (CI, the README's set-up command).
  execute_process(COMMAND "${GIT}" -c safe.directory=* -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
                  OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE head_failed ERROR_QUIET)
  if(NOT head_failed AND head)
    set(commit "${head}")
    execute_process(COMMAND "${GIT}" -c safe.directory=* -C "${SOURCE_DIR}" status --porcelain
                            --untracked-files=no
                    OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(changes)
      set(commit "${commit}-dirty")
    endif()
  endif()
endif()
set(text "// SPDX-License-Identifier: GPL-3.0-or-later\n// Written by cmake/write_build_id.cmake at build time.\n#include \"sim/build_id.hpp\"\n\nconst char* nacelle::sim::buildId() { return \"${VERSION}+${commit}\"; }\n")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()
