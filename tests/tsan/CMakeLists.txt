# SPDX-License-Identifier: GPL-3.0-or-later
# The rings of rt/link under ThreadSanitizer. Header-only code, compiled here with TSan so
# nothing uninstrumented sits between the threads.
add_executable(rings_tsan_test rings_tsan_test.cpp)
target_include_directories(rings_tsan_test PRIVATE ${PROJECT_SOURCE_DIR}/rt)
target_compile_options(rings_tsan_test PRIVATE -fsanitize=thread -O1 -g)
target_link_options(rings_tsan_test PRIVATE -fsanitize=thread)
target_link_libraries(rings_tsan_test PRIVATE nacelle_warnings)
add_test(NAME rings_tsan_test COMMAND rings_tsan_test)
set_tests_properties(rings_tsan_test PROPERTIES
  ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1 exitcode=66 second_deadlock_stack=1" LABELS sanitizer)
