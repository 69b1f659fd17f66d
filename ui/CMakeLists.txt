# The Qt 6 side of Nacelle: widgets and plots (QCustomPlot). Links the core, never the reverse.
find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets PrintSupport)
find_package(QCustomPlotQt6 REQUIRED)

add_library(nacelle_ui STATIC
  plots/move_figures.cpp
)
add_library(nacelle::ui ALIAS nacelle_ui)
target_include_directories(nacelle_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nacelle_ui PUBLIC nacelle::core Qt6::Widgets
                                 PRIVATE QCustomPlotQt6::QCustomPlotQt6 nacelle_warnings)
