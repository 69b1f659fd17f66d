# SPDX-License-Identifier: GPL-3.0-or-later
find_package(benchmark REQUIRED)
add_executable(nacelle_core_bench distribution_bench.cpp)
target_link_libraries(nacelle_core_bench PRIVATE nacelle_test_support benchmark::benchmark
                                                 nacelle_warnings)
# Runs each benchmark briefly so a broken one fails CI; the figures themselves come from a
# full run by hand (see the README), never from a timed assertion.
add_test(NAME nacelle_core_bench_runs
         COMMAND nacelle_core_bench --benchmark_min_time=0.01)

add_executable(nacelle_sim_bench simulation_bench.cpp)
target_link_libraries(nacelle_sim_bench PRIVATE nacelle_test_support nacelle::rt
                                                benchmark::benchmark nacelle_warnings)
add_test(NAME nacelle_sim_bench_runs COMMAND nacelle_sim_bench --benchmark_min_time=0.01)

add_executable(nacelle_plot_bench plot_bench.cpp)
target_link_libraries(nacelle_plot_bench PRIVATE nacelle::ui benchmark::benchmark nacelle_warnings)
add_test(NAME nacelle_plot_bench_runs COMMAND nacelle_plot_bench --benchmark_min_time=0.01)

add_executable(nacelle_dextar_bench dextar_bench.cpp)
target_link_libraries(nacelle_dextar_bench PRIVATE nacelle_test_support nacelle::rt
                                                   benchmark::benchmark nacelle_warnings)
add_test(NAME nacelle_dextar_bench_runs COMMAND nacelle_dextar_bench --benchmark_min_time=0.01)

add_executable(nacelle_study_bench study_bench.cpp)
target_link_libraries(nacelle_study_bench PRIVATE nacelle_study benchmark::benchmark
                                                  nacelle_warnings)
# --benchmark_min_time on the command line does not shorten the overhead benchmarks' own
# MinTime: the quick run skips them.
add_test(NAME nacelle_study_bench_runs
         COMMAND nacelle_study_bench --benchmark_min_time=0.01
                 --benchmark_filter=cell-)

add_executable(nacelle_identification_bench identification_bench.cpp)
target_link_libraries(nacelle_identification_bench PRIVATE nacelle_test_support
                                                           benchmark::benchmark nacelle_warnings)
# The solve only: the design alone takes longer than a quick run should.
add_test(NAME nacelle_identification_bench_runs
         COMMAND nacelle_identification_bench --benchmark_min_time=0.01
                 --benchmark_filter=solve)

set_tests_properties(nacelle_core_bench_runs nacelle_sim_bench_runs nacelle_plot_bench_runs
                     nacelle_dextar_bench_runs nacelle_study_bench_runs
                     nacelle_identification_bench_runs PROPERTIES LABELS bench)
