# SPDX-License-Identifier: GPL-3.0-or-later
# The Qt 6 side of Nacelle: widgets and plots (QCustomPlot). Links the core, never the reverse.
find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets PrintSupport Svg Concurrent)
find_package(QCustomPlotQt6 REQUIRED)

# Figures of a simulated move, for nacelle-sim (no link to nacelle-rt needed).
add_library(nacelle_figures STATIC
  plots/move_figures.cpp
  plots/crossing_figures.cpp
  plots/program_figures.cpp
  plots/study_figures.cpp
  plots/sweep_figure.cpp
  plots/figure_file.cpp
)
add_library(nacelle::figures ALIAS nacelle_figures)
# Each figure file keeps its own small helpers: a few files, nothing to batch.
set_target_properties(nacelle_figures PROPERTIES UNITY_BUILD OFF)
target_include_directories(nacelle_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_figures PUBLIC nacelle::model nacelle::experiment Qt6::Widgets
                                      PRIVATE Qt6::Svg QCustomPlotQt6::QCustomPlotQt6
                                              nacelle_warnings)

# The operator console's widgets.
add_library(nacelle_ui STATIC
  connection/rt_connection.cpp
  plots/live_plot.cpp
  plots/plot_keys.cpp
  view/archi_view.cpp
  view/five_bar_view.cpp
  panels/dextar_panel.cpp
  panels/machine_panel.cpp
  panels/home_dialog.cpp
  panels/value_field.cpp
  panels/jog_panel.cpp
  panels/move_panel.cpp
  panels/trajectory_panel.cpp
  panels/strategy_panel.cpp
  panels/settings_panel.cpp
  panels/comparison_panel.cpp
  plots/comparison_figure.cpp
  plots/telemetry_plots.cpp
  window/console_statistics.cpp
  window/estop_guard.cpp
  window/main_window.cpp
  window/dock.cpp
  window/console_layout.cpp
  window/archi_layout.cpp
  window/dextar_layout.cpp
  window/module_layout.cpp
  window/event_log.cpp
  window/console_status_bar.cpp
  window/key_jog.cpp
  window/question.cpp
  window/save_dialog.cpp
  window/direction_check_window.cpp
  widgets/eliding_combo_box.cpp
  widgets/message_line.cpp
  widgets/table_csv.cpp
  model/column_envelope.cpp
  model/telemetry_recorder.cpp
  model/telemetry_model.cpp
  model/direction_check.cpp
  model/strategy_window.cpp
  model/comparison_recording.cpp
  model/program_runner.cpp
  panels/program_step_table.cpp
  panels/program_editor.cpp
  panels/program_file_io.cpp
  panels/archi_preview_pane.cpp
  panels/dextar_preview_pane.cpp
  panels/program_run_controls.cpp
  panels/program_panel.cpp
  model/identification_runner.cpp
  panels/identify_panel.cpp
)
add_library(nacelle::ui ALIAS nacelle_ui)
# In two batches, not six: each batch instantiated the same Qt and Eigen templates again
# (73 s of compile in six, 42 s in two).
set_target_properties(nacelle_ui PROPERTIES AUTOMOC ON UNITY_BUILD_BATCH_SIZE 24)
target_compile_definitions(nacelle_ui PRIVATE NACELLE_VERSION="${PROJECT_VERSION}")
target_include_directories(nacelle_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_ui PUBLIC nacelle::model nacelle::program nacelle::config nacelle::link Qt6::Widgets
                                 Qt6::Svg QCustomPlotQt6::QCustomPlotQt6 nacelle_identify
                                 PRIVATE Qt6::Concurrent nacelle_warnings)
if(NACELLE_PCH)
  target_precompile_headers(nacelle_ui PRIVATE ui_pch.hpp)
  # The console's, which GCC takes only with the same definitions: the figures are given the
  # console's (they use none of them), not a second precompiled header of 17 s.
  target_compile_definitions(nacelle_figures PRIVATE QT_SVG_LIB QT_CONCURRENT_LIB
                                                     NACELLE_VERSION="${PROJECT_VERSION}")
  target_precompile_headers(nacelle_figures REUSE_FROM nacelle_ui)
endif()
