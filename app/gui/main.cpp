// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle: the operator GUI. Starts (or attaches to) a nacelle-rt and shows the machine.
#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QFile>
#include <QMessageBox>
#include <QPalette>
#include <QPushButton>
#include <QStyleFactory>
#include <QTimer>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <tuple>

#include "config/archi_config.hpp"
#include "config/config_error.hpp"
#include "config/dextar_config.hpp"
#include "config/program_file.hpp"
#include "config/resource_paths.hpp"
#include "connection/rt_connection.hpp"
#include "cpu_placement.hpp"
#include "licence.hpp"
#include "panels/machine_panel.hpp"
#include "panels/program_panel.hpp"
#include "window/console_statistics.hpp"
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

std::atomic<bool> g_quit_requested{false};

/// Without a display the window system cannot start: Qt's own word for it is an abort (134)
/// that advises reinstalling. Said instead as what is missing and what to run, exit 2.
constexpr int kNoDisplay = 2;

void sayNoDisplay(const QString& why) {
  std::fprintf(stderr,
               "nacelle: no display to open the console on: %s\n"
               "nacelle: run it in a desktop session, or on a virtual display (xvfb-run -a "
               "nacelle ...), or with no window at all (QT_QPA_PLATFORM=offscreen nacelle ...)\n",
               qPrintable(why));
}

/// -platform NAME on the command line: QApplication's, which chooses the window system.
bool platformGiven(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "-platform") == 0 || std::strcmp(argv[i], "--platform") == 0)
      return true;
  return false;
}

QtMessageHandler g_qt_messages = nullptr;  ///< Qt's handler, while QApplication starts

/// While QApplication starts: its one fatal message there is the platform plugin that could
/// not start (no display answered, none was named). Other messages go on to Qt's handler.
void onStartingMessage(QtMsgType type, const QMessageLogContext& context, const QString& text) {
  if (type != QtFatalMsg) {
    if (g_qt_messages != nullptr) g_qt_messages(type, context, text);
    return;
  }
  const QString platform = qEnvironmentVariable("QT_QPA_PLATFORM");
  sayNoDisplay(QString("the window system (%1) did not start, DISPLAY='%2' WAYLAND_DISPLAY='%3'")
                   .arg(platform.isEmpty() ? QString("Qt's default") : platform,
                        qEnvironmentVariable("DISPLAY"), qEnvironmentVariable("WAYLAND_DISPLAY")));
  std::_Exit(kNoDisplay);  // nothing to clean up yet: no window, no nacelle-rt started
}

extern "C" void onQuitSignal(int) {
  g_quit_requested.store(true);
}

/// The console's options, each once: QCommandLineParser keeps pointers to them.
struct ConsoleOptions {
  QCommandLineOption robot{
      "robot", "Robot: archi, dextar, or another module's name (with --attach).", "robot", "archi"};
  QCommandLineOption name{"name", "nacelle-rt instance name.", "name", "nacelle"};
  QCommandLineOption attach{"attach", "Attach to a running nacelle-rt; never start one."};
  QCommandLineOption config{"config", "Robot configuration file.", "file"};
  QCommandLineOption stats{
      "stats-json",
      "Benchmark mode: on exit write the session's frame rate, GUI thread load and event-loop "
      "latency to FILE (and the E-STOP button's screen position to FILE.estop at start).",
      "file"};
  QCommandLineOption rt_cpu{
      "rt-cpu", "CPU of the nacelle-rt this console starts (default its own: the last; -1 none).",
      "cpu"};
  QCommandLineOption rt_priority{
      "rt-priority",
      "SCHED_FIFO priority of the nacelle-rt this console starts (default 80; 0 none).",
      "priority"};
  QCommandLineOption program_file{
      "program", "Open this trajectory program (YAML) in the Program panel.", "file"};
};

/// What the window is built from: the robot's models as the console draws and previews them.
struct ConsoleRobot {
  QString name;
  bool module = false;  ///< another robot module: laid out from its channels, attached to
  nacelle::archi::ArchiModel archi;
  nacelle::config::DextarConfig dextar;
};

/// The robot of --robot and its configuration, checked before any window or nacelle-rt: a bad
/// value is an error at once. Null after saying why.
std::optional<ConsoleRobot> loadRobot(const QCommandLineParser& parser, const ConsoleOptions& o) {
  ConsoleRobot robot;
  robot.name = parser.value(o.robot);
  // Any other robot module runs in a program built on the RT host: its console attaches to it
  // and lays its plots out from the channels it declares.
  robot.module = robot.name != "archi" && robot.name != "dextar";
  if (robot.module &&
      (!parser.isSet(o.attach) || parser.isSet(o.config) || parser.isSet(o.program_file))) {
    std::fprintf(stderr,
                 "nacelle: --robot: unknown robot '%s' (archi and dextar start their "
                 "nacelle-rt; another robot module's console attaches to the program that runs "
                 "it: give --attach and --name, without --config or --program)\n",
                 qPrintable(robot.name));
    return std::nullopt;
  }
  const std::filesystem::path config_path =
      parser.isSet(o.config) ? std::filesystem::path(parser.value(o.config).toStdString())
                             : nacelle::config::defaultRobotConfig(robot.name.toStdString());
  if (parser.isSet(o.program_file)) {
    try {
      nacelle::config::loadProgram(parser.value(o.program_file).toStdString(),
                                   robot.name.toStdString());
    } catch (const nacelle::config::ConfigError& e) {
      std::fprintf(stderr, "nacelle: --program: %s\n", e.what());
      return std::nullopt;
    }
  }
  try {
    // The console reads nothing of a module's configuration.
    if (robot.name == "dextar")
      robot.dextar = nacelle::config::loadDextarConfig(config_path);
    else if (!robot.module)
      robot.archi = nacelle::config::loadArchiModel(config_path);
  } catch (const nacelle::config::ConfigError& e) {
    std::fprintf(stderr, "nacelle: robot configuration: %s\n", e.what());
    return std::nullopt;
  }
  return robot;
}

/// The connection's options; the RT's CPU and priority checked here, so that a typo is an error
/// at once, not a nacelle-rt that never comes. Null after saying why.
std::optional<nacelle::ui::RtConnection::Options> connectionOptions(
    const QCommandLineParser& parser, const ConsoleOptions& o) {
  nacelle::ui::RtConnection::Options options;
  options.name = parser.value(o.name);
  options.robot = parser.value(o.robot);
  options.config = parser.value(o.config);
  options.attach_only = parser.isSet(o.attach);
  for (const auto& [option, low, high] :
       {std::tuple{&o.rt_cpu, -1, 1023}, std::tuple{&o.rt_priority, 0, 99}}) {
    if (!parser.isSet(*option)) continue;
    bool ok = false;
    const int value = parser.value(*option).toInt(&ok);
    if (!ok || value < low || value > high) {
      std::fprintf(stderr, "nacelle: --%s: expected %d to %d, got '%s'\n",
                   qPrintable(option->names().first()), low, high,
                   qPrintable(parser.value(*option)));
      return std::nullopt;
    }
  }
  options.rt_cpu = parser.value(o.rt_cpu);
  options.rt_priority = parser.value(o.rt_priority);
  return options;
}

/// A module's console is laid out from its channels: its RT must be there first (5 s at most).
bool waitForModule(nacelle::ui::RtConnection& rt, const ConsoleRobot& robot) {
  rt.start();
  QElapsedTimer waited;
  waited.start();
  while (!rt.connected() && waited.elapsed() < 5000)
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  if (!rt.connected())
    std::fprintf(stderr, "nacelle: no program runs robot %s as '%s' (waited 5 s)\n",
                 qPrintable(robot.name), qPrintable(rt.options().name));
  return rt.connected();
}

std::unique_ptr<nacelle::ui::MainWindow> makeWindow(nacelle::ui::RtConnection& rt,
                                                    const ConsoleRobot& robot) {
  if (robot.module) return std::make_unique<nacelle::ui::MainWindow>(rt, robot.name);
  if (robot.name == "dextar")
    return std::make_unique<nacelle::ui::MainWindow>(
        rt, robot.dextar.model, robot.dextar.control.torque_limit, nullptr, &robot.dextar.control);
  return std::make_unique<nacelle::ui::MainWindow>(rt, robot.archi);
}

/// SIGTERM (logout, kill), SIGHUP (its terminal closed) and SIGINT (Ctrl-C) do what Quit does
/// once answered: the window closes (no question: no one may be there to answer it), and the
/// nacelle-rt this console started makes a controlled stop and exits. The handler only sets a
/// flag; the GUI thread acts on it.
void quitOnSignals(QTimer& quit_watch, nacelle::ui::MainWindow& window) {
  struct sigaction action {};
  action.sa_handler = onQuitSignal;
  sigemptyset(&action.sa_mask);
  for (const int signal : {SIGTERM, SIGHUP, SIGINT}) sigaction(signal, &action, nullptr);
  QObject::connect(&quit_watch, &QTimer::timeout, [&quit_watch, &window] {
    if (!g_quit_requested.load()) return;
    quit_watch.stop();
    window.closeWithoutAsking();
    QApplication::quit();
  });
  quit_watch.start(50);
}

/// --stats-json: the session's figures on exit, the E-STOP's place on the screen at start.
std::unique_ptr<nacelle::ui::ConsoleStatistics> benchmarkMode(nacelle::ui::MainWindow& window,
                                                              const QString& file) {
  auto statistics = std::make_unique<nacelle::ui::ConsoleStatistics>(file);
  QObject::connect(&window, &nacelle::ui::MainWindow::frameDrawn, statistics.get(),
                   &nacelle::ui::ConsoleStatistics::frame);
  QTimer::singleShot(1000, &window, [&window, file] {
    const QPushButton* estop = window.machinePanel()->estopButton();
    const QPoint centre = estop->mapToGlobal(estop->rect().center());
    QFile out(file + ".estop");
    if (out.open(QIODevice::WriteOnly | QIODevice::Truncate))
      out.write(QString("%1 %2\n").arg(centre.x()).arg(centre.y()).toUtf8());
  });
  return statistics;
}

}  // namespace

int main(int argc, char** argv) {
  // QApplication takes some options for itself (the xcb platform eats -name/--name): read ours
  // from the command line as given.
  QStringList arguments;
  for (int i = 0; i < argc; ++i) arguments << QString::fromLocal8Bit(argv[i]);
  // --help and --version answer anywhere, like every other program's: without a display the
  // window system would abort before the parser could print them.
  for (const QString& a : arguments)
    if (a == "--help" || a == "-h" || a == "--help-all" || a == "--version" || a == "-v")
      qputenv("QT_QPA_PLATFORM", "offscreen");
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && !platformGiven(argc, argv) &&
      qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
    sayNoDisplay("neither DISPLAY nor WAYLAND_DISPLAY is set");
    return kNoDisplay;
  }
  g_qt_messages = qInstallMessageHandler(onStartingMessage);
  QApplication app(argc, argv);
  qInstallMessageHandler(g_qt_messages);  // started: a fatal message now is Qt's own
  QApplication::setApplicationName("nacelle");
  // --version prints "nacelle <version>": the notice goes on the lines after it.
  QApplication::setApplicationVersion(NACELLE_VERSION "\n" NACELLE_LICENCE_NOTICE);
  QCommandLineParser parser;
  parser.setApplicationDescription("Nacelle operator console");
  parser.addHelpOption();
  parser.addVersionOption();
  const ConsoleOptions o;
  parser.addOptions(
      {o.robot, o.name, o.attach, o.config, o.stats, o.rt_cpu, o.rt_priority, o.program_file});
  parser.process(arguments);
  const std::optional<ConsoleRobot> robot = loadRobot(parser, o);
  if (!robot) return 2;
  darkTheme(app);
  const std::optional<nacelle::ui::RtConnection::Options> options = connectionOptions(parser, o);
  if (!options) return 2;
  // Before the connection's thread and nacelle-rt are started: both inherit the placement (the
  // RT loop itself is pinned by nacelle-rt). An attached console avoids the default RT CPU.
  const QString placement = nacelle::gui::keepOffCpu(
      nacelle::gui::rtCpuToAvoid(options->attach_only ? QString() : options->rt_cpu));
  nacelle::ui::RtConnection rt(*options);
  if (robot->module && !waitForModule(rt, *robot)) return 2;
  const std::unique_ptr<nacelle::ui::MainWindow> window = makeWindow(rt, *robot);
  if (parser.isSet(o.program_file)) window->programPanel()->open(parser.value(o.program_file));
  window->show();
  if (!placement.isEmpty()) {
    std::fprintf(stderr, "nacelle: %s\n", qPrintable(placement));
    emit rt.message(placement);
  }
  if (!robot->module) rt.start();
  QTimer quit_watch;
  quitOnSignals(quit_watch, *window);
  std::unique_ptr<nacelle::ui::ConsoleStatistics> statistics;
  if (parser.isSet(o.stats)) statistics = benchmarkMode(*window, parser.value(o.stats));
  const int code = app.exec();
  if (statistics && !statistics->write(parser.value(o.stats))) {
    std::fprintf(stderr, "nacelle: cannot write %s\n", qPrintable(parser.value(o.stats)));
    return 1;
  }
  return code;
}
