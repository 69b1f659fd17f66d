# The operator GUI's widgets (Qt 6 Widgets and QCustomPlot). The panels arrive with the GUI
# issue; the target exists now so the dependencies resolve on every build and a wrong
# dependency arrow fails to link from the start.
find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets)
find_package(QCustomPlotQt6 REQUIRED)

add_library(nacelle_ui INTERFACE)
add_library(nacelle::ui ALIAS nacelle_ui)
target_link_libraries(nacelle_ui INTERFACE nacelle::core Qt6::Widgets QCustomPlotQt6::QCustomPlotQt6)
