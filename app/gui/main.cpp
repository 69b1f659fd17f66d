// nacelle: the operator GUI. Starts (or attaches to) a nacelle-rt and shows the machine.
#include <QApplication>
#include <QCommandLineParser>
#include <QMessageBox>
#include <QPalette>
#include <QStyleFactory>
#include <cstdio>

#include "config/archi_config.hpp"
#include "config/config_error.hpp"
#include "config/resource_paths.hpp"
#include "connection/rt_connection.hpp"
#include "window/main_window.hpp"

namespace {

void darkTheme(QApplication& app) {
  app.setStyle(QStyleFactory::create("Fusion"));
  QPalette p;
  p.setColor(QPalette::Window, QColor(37, 40, 45));
  p.setColor(QPalette::WindowText, QColor(220, 224, 230));
  p.setColor(QPalette::Base, QColor(28, 30, 34));
  p.setColor(QPalette::AlternateBase, QColor(45, 48, 54));
  p.setColor(QPalette::Text, QColor(220, 224, 230));
  p.setColor(QPalette::Button, QColor(52, 56, 62));
  p.setColor(QPalette::ButtonText, QColor(220, 224, 230));
  p.setColor(QPalette::Highlight, QColor(66, 165, 245));
  p.setColor(QPalette::HighlightedText, Qt::black);
  p.setColor(QPalette::ToolTipBase, QColor(52, 56, 62));
  p.setColor(QPalette::ToolTipText, QColor(230, 230, 230));
  p.setColor(QPalette::Disabled, QPalette::ButtonText, QColor(110, 114, 120));
  p.setColor(QPalette::Disabled, QPalette::WindowText, QColor(110, 114, 120));
  p.setColor(QPalette::Disabled, QPalette::Text, QColor(110, 114, 120));
  app.setPalette(p);
}

}  // namespace

int main(int argc, char** argv) {
  // QApplication takes some options for itself (the xcb platform eats -name/--name): read ours
  // from the command line as given.
  QStringList arguments;
  for (int i = 0; i < argc; ++i) arguments << QString::fromLocal8Bit(argv[i]);
  QApplication app(argc, argv);
  QApplication::setApplicationName("nacelle");
  QCommandLineParser parser;
  parser.setApplicationDescription("Nacelle operator console");
  parser.addHelpOption();
  const QCommandLineOption robot("robot", "Robot: archi.", "robot", "archi");
  const QCommandLineOption name("name", "nacelle-rt instance name.", "name", "nacelle");
  const QCommandLineOption attach("attach", "Attach to a running nacelle-rt; never start one.");
  const QCommandLineOption config("config", "Robot configuration file.", "file");
  parser.addOptions({robot, name, attach, config});
  parser.process(arguments);
  if (parser.value(robot) != "archi") {
    std::fprintf(stderr, "nacelle: --robot: '%s' is not available in the GUI yet (known: archi)\n",
                 qPrintable(parser.value(robot)));
    return 2;
  }
  nacelle::archi::ArchiModel model;
  try {
    model = nacelle::config::loadArchiModel(
        parser.isSet(config) ? std::filesystem::path(parser.value(config).toStdString())
                             : nacelle::config::defaultRobotConfig("archi"));
  } catch (const nacelle::config::ConfigError& e) {
    std::fprintf(stderr, "nacelle: robot configuration: %s\n", e.what());
    return 2;
  }
  darkTheme(app);
  nacelle::ui::RtConnection::Options options;
  options.name = parser.value(name);
  options.robot = parser.value(robot);
  options.config = parser.value(config);
  options.attach_only = parser.isSet(attach);
  nacelle::ui::RtConnection rt(options);
  nacelle::ui::MainWindow window(rt, model);
  window.resize(1500, 900);
  window.show();
  rt.start();
  return app.exec();
}
