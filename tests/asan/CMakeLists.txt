# SPDX-License-Identifier: GPL-3.0-or-later
# The shared-memory link and what reads it (rings, status, texts), under AddressSanitizer and
# UndefinedBehaviorSanitizer in every build: the code a scribbling client reaches first, where
# the memory-safety bugs were found. Compiled here from source with the sanitizers, so nothing
# uninstrumented sits between the test and the reads. (The whole of the link, the machines and
# the programs under the sanitizers is the "asan" preset: too long a build for every CI run.)
add_executable(link_asan_test
  ${PROJECT_SOURCE_DIR}/tests/unit/ring_scribble_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/unit/segment_text_test.cpp
  ${PROJECT_SOURCE_DIR}/rt/link/segment.cpp
  ${PROJECT_SOURCE_DIR}/rt/link/link_client.cpp
  ${PROJECT_SOURCE_DIR}/rt/link/link_names.cpp
  ${PROJECT_SOURCE_DIR}/rt/link/name_lock.cpp
  ${PROJECT_SOURCE_DIR}/rt/link/segment_guard.cpp
  ${PROJECT_SOURCE_DIR}/rt/link/channel_list.cpp
)
# One batch: each of its files parsed GoogleTest or the link's headers again, instrumented.
set_target_properties(link_asan_test PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
target_include_directories(link_asan_test PRIVATE ${PROJECT_SOURCE_DIR}/rt)
target_compile_options(link_asan_test PRIVATE -fsanitize=address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 -g1)
target_link_options(link_asan_test PRIVATE -fsanitize=address,undefined)
target_link_libraries(link_asan_test PRIVATE GTest::gtest_main nacelle_warnings)
gtest_discover_tests(link_asan_test TEST_PREFIX "asan." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sanitizer
                     ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:exitcode=66;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
