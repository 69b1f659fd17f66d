// SPDX-License-Identifier: GPL-3.0-or-later
#include "window/main_window.hpp"
#include "window/restyle.hpp"
#include "window/save_dialog.hpp"


#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "config/archi_config.hpp"
#include "licence.hpp"
#include "link/link_names.hpp"
#include "panels/comparison_panel.hpp"
#include "panels/dextar_panel.hpp"
#include "panels/jog_panel.hpp"
#include "panels/machine_panel.hpp"
#include "panels/program_panel.hpp"
#include "panels/strategy_panel.hpp"
#include "panels/trajectory_panel.hpp"
#include "plots/live_plot.hpp"
#include "plots/plot_keys.hpp"
#include "units/angles.hpp"
#include "view/five_bar_view.hpp"
#include "view/mechanism_view.hpp"
#include "widgets/message_line.hpp"
#include "window/console_status_bar.hpp"
#include "window/estop_guard.hpp"
#include "window/event_log.hpp"
#include "window/key_jog.hpp"
#include "window/question.hpp"

namespace nacelle::ui {
namespace {

const QColor kDrive[4] = {QColor(79, 195, 247), QColor(239, 83, 80), QColor(102, 187, 106),
                          QColor(206, 147, 216)};
const QColor kAxis[3] = {QColor(79, 195, 247), QColor(239, 83, 80), QColor(230, 230, 230)};

/// How a dock's panel scrolls when the dock is smaller than the panel.
enum class Scroll {
  kBoth,
  /// Vertically only: for a panel laid out to fit the column, whose last line holds its
  /// messages; a horizontal bar would sit over them ("archi-paper: done" was hidden under one
  /// at 1366 × 768, brought by the vertical bar's 12 px).
  kVertical,
};

QDockWidget* dock(QMainWindow* window, const QString& title, QWidget* content,
                  Qt::DockWidgetArea area, Scroll scrolling = Scroll::kBoth) {
  auto* d = new QDockWidget(title, window);
  d->setObjectName(title);
  if (title == "Machine") {
    d->setWidget(content);  // the E-STOP is never scrolled out of view
  } else {
    // On a small screen a dock scrolls rather than forcing the window past the screen.
    auto* scroll = new QScrollArea(d);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    if (scrolling == Scroll::kVertical) {
      scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
      // No narrower than what it holds: with no horizontal bar, a narrower dock would cut
      // off the panel's right side (the plots' right axes, when the left column was widened).
      scroll->setMinimumWidth(content->minimumSizeHint().width() +
                              scroll->verticalScrollBar()->sizeHint().width());
    }
    scroll->setWidget(content);
    d->setWidget(scroll);
  }
  window->addDockWidget(area, d);
  return d;
}

/// The title of the dock that holds `w` ("Jog", "Machine"), or its object name.
QString panelTitle(const QWidget* w) {
  for (const QWidget* p = w; p != nullptr; p = p->parentWidget())
    if (const auto* d = qobject_cast<const QDockWidget*>(p)) return d->windowTitle();
  return w->objectName();
}

/// The first size of the window: what fits the screen, up to 1500 × 900.
QSize fittedSize(const QWidget* w) {
  const QScreen* screen = w->screen() != nullptr ? w->screen() : QGuiApplication::primaryScreen();
  if (screen == nullptr) return {1500, 900};
  const QRect free = screen->availableGeometry();
  return {std::min(1500, free.width() * 97 / 100), std::min(900, free.height() * 94 / 100)};
}

}  // namespace

MainWindow::MainWindow(RtConnection& rt, const archi::ArchiModel& model, QWidget* parent)
    : QMainWindow(parent), rt_(rt) {
  setWindowTitle(QString("Nacelle — ARCHI (%1)").arg(rt.options().name));
  view_ = new MechanismView(model, this);
  setCentralWidget(view_);

  machine_ = new MachinePanel(rt_, this);
  jog_ = new JogPanel(rt_, link::RobotKind::kArchi, this);
  trajectory_ = new TrajectoryPanel(rt_, model, this);
  strategy_ = new StrategyPanel(rt_, this);
  // Where the goal typed in the trajectory panel would put the nacelle, before Run.
  connect(trajectory_, &TrajectoryPanel::goalChanged, view_, &MechanismView::setGoalPreview);
  const archi::Pose goal = trajectory_->goal();
  view_->setGoalPreview(goal.x(), goal.y(), goal.z());
  // Left column, top to bottom: which RT, the machine, then the motion panels as tabs.
  connection_box_ = new QWidget(this);
  dock(this, "Connection", connection_box_, Qt::LeftDockWidgetArea);
  dock(this, "Machine", machine_, Qt::LeftDockWidgetArea);
  QDockWidget* trajectory_dock =
      dock(this, "Trajectory", trajectory_, Qt::LeftDockWidgetArea, Scroll::kVertical);
  QDockWidget* jog_dock = dock(this, "Jog", jog_, Qt::LeftDockWidgetArea);
  QDockWidget* strategy_dock = dock(this, "Strategy", strategy_, Qt::LeftDockWidgetArea);
  tabifyDockWidget(trajectory_dock, jog_dock);
  stopJogWhenHidden(jog_dock);
  tabifyDockWidget(jog_dock, strategy_dock);
  trajectory_dock->raise();

  forces_ = new LivePlot(
      "drive force", "N",
      {{"F1", kDrive[0]}, {"F2", kDrive[1]}, {"F3", kDrive[2]}, {"F4", kDrive[3]}}, this);
  // One unit per axis: θ on its own, right-hand axis.
  errors_ = new LivePlot("tracking error", "mm", "deg",
                         {{"x", kAxis[0]}, {"y", kAxis[1]}, {"θ", kAxis[2], true}}, this);
  null_ = new LivePlot("null-space projection", "N",
                       {{"n1", kDrive[0]}, {"n2", kDrive[1]}, {"n3", kDrive[2]}, {"n4", kDrive[3]}},
                       this);
  velocities_ = new LivePlot("velocity", "m/s", "rad/s",
                             {{"ẋ", kAxis[0]}, {"ẏ", kAxis[1]}, {"θ̇", kAxis[2], true}}, this);
  accelerations_ = new LivePlot("acceleration", "m/s²", "rad/s²",
                                {{"ẍ", kAxis[0]}, {"ÿ", kAxis[1]}, {"θ̈", kAxis[2], true}}, this);
  // At rest a signal is drawn flat within these spans, not magnified to its rounding noise
  // (the null-space projection of min-2 is ±1e-9 N).
  forces_->setMinimumSpan(20.0);
  errors_->setMinimumSpan(0.05, 0.05);
  null_->setMinimumSpan(20.0);
  velocities_->setMinimumSpan(0.01, 0.05);
  accelerations_->setMinimumSpan(0.1, 0.5);
  plots_ = {forces_, errors_, null_, velocities_, accelerations_};
  auto* plots = new QSplitter(Qt::Vertical, this);
  for (LivePlot* p : plots_) {
    plots->addWidget(p);
    // One time title, under the stack: on a 768-pixel screen every line counts.
    p->setTimeAxisTitleVisible(p == plots_.back());
  }
  QDockWidget* plots_dock = dock(this, "Plots", plots, Qt::RightDockWidgetArea, Scroll::kVertical);
  comparison_ = new ComparisonPanel(rt_, model, this);
  QDockWidget* comparison_dock = dock(this, "Comparison", comparison_, Qt::RightDockWidgetArea);
  tabifyDockWidget(plots_dock, comparison_dock);
  program_ = new ProgramPanel(rt_, model, this);
  QDockWidget* program_dock = dock(this, "Program", program_, Qt::RightDockWidgetArea);
  tabifyDockWidget(comparison_dock, program_dock);
  connect(program_, &ProgramPanel::pathChanged, view_, &MechanismView::setProgramPath);
  plots_dock->raise();
  plots_dock_ = plots_dock;
  buildShell();
}

MainWindow::MainWindow(RtConnection& rt, const five_bar::FiveBarModel& model, double torque_limit,
                       QWidget* parent, const control::FiveBarControlSettings* control)
    : QMainWindow(parent), rt_(rt), dextar_(true) {
  setWindowTitle(QString("Nacelle — DexTAR (%1)").arg(rt.options().name));
  five_bar_view_ = new FiveBarView(model, torque_limit, this);
  setCentralWidget(five_bar_view_);
  machine_ = new MachinePanel(rt_, this);
  jog_ = new JogPanel(rt_, link::RobotKind::kDextar, this);
  dextar_panel_ = new DextarPanel(rt_, this);
  connection_box_ = new QWidget(this);
  dock(this, "Connection", connection_box_, Qt::LeftDockWidgetArea);
  dock(this, "Machine", machine_, Qt::LeftDockWidgetArea);
  QDockWidget* crossing_dock = dock(this, "Crossing", dextar_panel_, Qt::LeftDockWidgetArea);
  QDockWidget* jog_dock = dock(this, "Jog", jog_, Qt::LeftDockWidgetArea);
  tabifyDockWidget(crossing_dock, jog_dock);
  stopJogWhenHidden(jog_dock);
  crossing_dock->raise();

  forces_ = new LivePlot("motor torque", "N·m",
                         {{"τ1 applied", kDrive[0]},
                          {"τ2 applied", kDrive[1]},
                          {"τ1 asked", kDrive[0].darker(160)},
                          {"τ2 asked", kDrive[1].darker(160)}},
                         this);
  errors_ =
      new LivePlot("joint error q − q_d", "deg", {{"q1", kDrive[0]}, {"q2", kDrive[1]}}, this);
  singularity_ = new LivePlot("δ (Type 2 distance) and σ", "",
                              {{"δ", kAxis[2]}, {"σ (τ* weight)", kDrive[2]}}, this);
  singularity_->setValueAxisTitle("δ, σ");  // both without a unit
  velocities_ =
      new LivePlot("end-effector velocity", "m/s", {{"ẋ", kAxis[0]}, {"ẏ", kAxis[1]}}, this);
  forces_->setMinimumSpan(0.2);
  errors_->setMinimumSpan(0.05);
  singularity_->setMinimumSpan(0.2);
  velocities_->setMinimumSpan(0.01);
  plots_ = {forces_, errors_, singularity_, velocities_};
  auto* plots = new QSplitter(Qt::Vertical, this);
  for (LivePlot* p : plots_) {
    plots->addWidget(p);
    // One time title, under the stack: on a 768-pixel screen every line counts.
    p->setTimeAxisTitleVisible(p == plots_.back());
  }
  plots_dock_ = dock(this, "Plots", plots, Qt::RightDockWidgetArea, Scroll::kVertical);
  if (control != nullptr) {
    program_ = new ProgramPanel(rt_, model, *control, this);
    tabifyDockWidget(plots_dock_, dock(this, "Program", program_, Qt::RightDockWidgetArea));
    plots_dock_->raise();
  }
  buildShell();
}

void MainWindow::askRestart() {
  const link::MachineState state = rt_.status().state;
  if (!rt_.connected() || state == link::MachineState::kDisabled ||
      state == link::MachineState::kFault || state == link::MachineState::kEstop) {
    rt_.restart();
    return;
  }
  // The drives are on (perhaps moving): a restart drops them. Not without a word.
  askQuestion(this, "restartQuestion", "Restart nacelle-rt?",
              QString("The robot is %1. Restarting nacelle-rt stops it and switches the drives "
                      "off. Restart?")
                  .arg(link::stateName(state).data()),
              [this](bool yes) {
                if (yes) rt_.restart();
              });
}

void MainWindow::stopJogWhenHidden(QDockWidget* jog_dock) {
  // A tab over the Jog panel leaves it "visible" to Qt: the dock says when it goes out of
  // sight, and a jog never runs from a panel the operator cannot see.
  connect(jog_dock, &QDockWidget::visibilityChanged, jog_, [this](bool visible) {
    if (!visible) jog_->stopJog();
  });
}

void MainWindow::buildShell() {
  event_log_ = new EventLog(this);
  QDockWidget* events_dock = dock(this, "Events", event_log_, Qt::BottomDockWidgetArea);

  // Connection: which nacelle-rt, its pid and rate, and a restart.
  QWidget* connection_box = connection_box_;
  // The text wraps and the button sits under it: the left column is 270 px on a small screen.
  auto* connection_layout = new QVBoxLayout(connection_box);
  connection_layout->setContentsMargins(6, 2, 6, 2);
  connection_ = new QLabel(connection_box);
  connection_->setWordWrap(true);
  auto* restart = new QPushButton("Restart nacelle-rt", connection_box);
  restart->setToolTip("Stop the nacelle-rt this console started and start a new one");
  restart_button_ = restart;
  connect(restart, &QPushButton::clicked, this, &MainWindow::askRestart);
  connection_layout->addWidget(connection_);
  connection_layout->addWidget(restart, 0, Qt::AlignLeft);

  // The left column runs down to the status bar: the event log sits under the mechanism and
  // the plots, and the motion panels keep its height on a 768-pixel screen.
  setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
  // The connection and the machine take the height they need and no more: their docks are
  // capped, so the spare height goes to the motion panels under them.
  for (QWidget* fixed : {connection_box_, static_cast<QWidget*>(machine_)})
    for (QDockWidget* d : findChildren<QDockWidget*>())
      if (d->widget() == fixed || d->isAncestorOf(fixed))
        d->setMaximumHeight(fixed->sizeHint().height() +
                            2 * connection_->fontMetrics().lineSpacing() + 8);
  // The plots get as much width as the mechanism; the log a few lines.
  resizeDocks({plots_dock_}, {620}, Qt::Horizontal);
  resizeDocks({events_dock}, {130}, Qt::Vertical);

  status_bar_ = new ConsoleStatusBar(statusBar(), this);

  auto* file = menuBar()->addMenu("&File");
  file->addAction("Export force plot…", this, [this] {
    askSaveFile(this, "Export plot", "forces.png", "PNG (*.png);;PDF (*.pdf)",
                [this](const QString& name) { forces_->exportImage(name); });
  });
  record_action_ =
      file->addAction("Start &recording…", QKeySequence(Qt::CTRL | Qt::Key_R), this, [this] {
        if (recorder_.recording()) {
          stopRecording();
          return;
        }
        askSaveFile(this, "Record telemetry", "nacelle-telemetry.csv", "CSV (*.csv)",
                    [this](const QString& name) { startRecording(name); });
      });
  record_action_->setToolTip("Write every telemetry sample (2 kHz) to CSV; PlotJuggler opens it");
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);
  auto* machine = menuBar()->addMenu("&Machine");
  machine->addAction("E-stop (Esc)", machine_, &MachinePanel::estop);  // Esc: the shortcut below
  restart_action_ = machine->addAction("Restart nacelle-rt", this, &MainWindow::askRestart);
  buildViewMenu();
  buildHelpMenu();
  // One time axis down the stack: the same margins in every plot.
  LivePlot::alignTimeAxes(plots_);
  new PlotKeys(pause_action_, plots_, this);
  // Paused plots share one time axis and one cursor: what one shows, all show.
  for (LivePlot* p : plots_) {
    connect(p, &LivePlot::timeRangeChanged, this, [this, p](double from, double to) {
      for (LivePlot* other : plots_)
        if (other != p) other->setTimeRange(from, to);
    });
    connect(p, &LivePlot::cursorMoved, this, [this, p](double t) {
      for (LivePlot* other : plots_)
        if (other != p) other->setCursorTime(t);
    });
  }
  // E-stop on a press on its button's area and on Esc, whatever menu, pop-up or dialog is
  // open and whatever has the keyboard.
  estop_guard_ = new EstopGuard(
      machine_->estopButton(), [this] { machine_->estop(); }, this);
  // Every panel's message, whole, in the event log: a panel shows what fits its space.
  for (MessageLine* m : findChildren<MessageLine*>()) {
    if (!m->logged()) continue;
    connect(m, &MessageLine::said, this, [this, m](const QString& text) {
      QWidget* panel = m->parentWidget();
      log(QString("%1: %2").arg(panel != nullptr ? panelTitle(panel) : QString("console"), text));
    });
  }

  connect(&rt_, &RtConnection::connectionChanged, this, &MainWindow::onConnection);
  connect(&rt_, &RtConnection::message, this, &MainWindow::log);
  frame_ = new QTimer(this);
  frame_->setInterval(33);  // 30 Hz: plots and view
  connect(frame_, &QTimer::timeout, this, [this] {
    drainTelemetry();
    drainEvents();
    updateStatusBar();
    emit frameDrawn();
  });
  frame_->start();
  new KeyJog(jog_, !dextar_, this);  // Ctrl + arrows, wherever the keyboard is

  default_layout_ = saveState();  // what View → Reset layout returns to
  QSettings settings("Nacelle", "nacelle");
  // A layout saved on a larger screen is not forced onto a smaller one (it squeezed the plots
  // to 120 px at 1366 × 768): it is restored only if the screen is at least as large.
  const QScreen* screen =
      this->screen() != nullptr ? this->screen() : QGuiApplication::primaryScreen();
  const QSize available = screen != nullptr ? screen->availableGeometry().size() : QSize();
  const QSize saved_on = settings.value("screen").toSize();
  const bool fits = saved_on.isValid() && available.isValid() &&
                    saved_on.width() <= available.width() &&
                    saved_on.height() <= available.height();
  if (!fits || !restoreGeometry(settings.value("geometry").toByteArray())) resize(fittedSize(this));
  if (fits) restoreState(settings.value(layoutKey()).toByteArray());
  keepMachinePanelInView();
  onConnection(rt_.connected());
}

void MainWindow::buildViewMenu() {
  auto* view = menuBar()->addMenu("&View");
  pause_action_ = view->addAction("&Pause plots", QKeySequence(Qt::Key_P), this,
                                  [this](bool paused) { setPlotsPaused(paused); });
  pause_action_->setCheckable(true);
  pause_action_->setToolTip("Freeze the plots to analyse them; the samples keep coming in");
  auto* window_menu = view->addMenu("Plot &window");
  auto* windows = new QActionGroup(this);
  for (const double seconds : {2.0, 5.0, 10.0, 30.0}) {
    QAction* a = window_menu->addAction(QString("%1 s").arg(seconds), this, [this, seconds] {
      for (LivePlot* p : plots_) p->setWindow(seconds);
    });
    a->setCheckable(true);
    a->setChecked(plots_.front()->window() == seconds);
    a->setData(seconds);
    windows->addAction(a);
  }
  view->addSeparator();
  // Every panel, checked while shown; the Machine panel (the E-STOP) cannot be hidden.
  QList<QDockWidget*> docks = findChildren<QDockWidget*>();
  std::sort(docks.begin(), docks.end(),
            [](QDockWidget* a, QDockWidget* b) { return a->windowTitle() < b->windowTitle(); });
  for (QDockWidget* d : docks) view->addAction(d->toggleViewAction());
  view->addSeparator();
  view->addAction("&Reset layout", this, &MainWindow::resetLayout)
      ->setToolTip("Every panel back where it was at the first start");
}

void MainWindow::buildHelpMenu() {
  auto* help = menuBar()->addMenu("&Help");
  help->addAction("&Keyboard shortcuts", QKeySequence::HelpContents, this, [this] {
    showNote("Keyboard shortcuts",
             "<table cellspacing=4>"
             "<tr><td><b>Esc</b></td><td>E-STOP, from anywhere in the console</td></tr>"
             "<tr><td><b>Ctrl + ← / →</b></td><td>jog x while held</td></tr>"
             "<tr><td><b>Ctrl + ↑ / ↓</b></td><td>jog y while held</td></tr>" +
                 QString(dextar_ ? ""
                                 : "<tr><td><b>Ctrl + PgUp / PgDn</b></td><td>jog θ while "
                                   "held</td></tr>") +
                 "<tr><td><b>P</b></td><td>pause / resume the plots (with the pointer over "
                 "the plots, even while typing in a field; a click on a plot takes the "
                 "keyboard)</td></tr>"
                 "<tr><td><b>click a legend entry</b></td><td>hide / show that channel "
                 "(struck through while hidden)</td></tr>"
                 "<tr><td colspan=2>paused: wheel zooms, drag pans, Shift + drag zooms to a "
                 "box, double-click shows the whole window fitted to its data, the cursor "
                 "shows every value</td></tr>"
                 "<tr><td><b>Ctrl + R</b></td><td>start / stop recording</td></tr>"
                 "<tr><td><b>Ctrl + Q</b></td><td>quit (a console-started nacelle-rt "
                 "stops the robot first)</td></tr>"
                 "</table>");
  });
  help->addAction("&About Nacelle", this, [this] { showNote("About Nacelle", aboutText()); });
}

QString MainWindow::aboutText() const {
  return QString(
             "<b>Nacelle %1</b> — operator console for %2<br>"
             "Qt %3 (built with %4)<br>"
             "shared-memory link ABI %5; nacelle-rt: %6<br><br>" NACELLE_COPYRIGHT
             "<br>Licence GPL-3.0-or-later: you may change and "
             "redistribute it under its terms (see LICENSE). There is NO WARRANTY, to the "
             "extent permitted by law. Plots: QCustomPlot (GPL-3.0-or-later).")
      .arg(NACELLE_VERSION, dextar_ ? "DexTAR" : "ARCHI", qVersion(), QT_VERSION_STR)
      .arg(link::kAbiVersion)
      .arg(rt_.connected() ? QString("pid %1, %2 Hz, same ABI").arg(rt_.rtPid()).arg(rt_.rate())
                           : QString("not connected"));
}

void MainWindow::showNote(const QString& title, const QString& html) {
  // Modeless, like every dialog of the console: the E-STOP stays in reach.
  auto* box = new QMessageBox(QMessageBox::Information, title, html, QMessageBox::Close, this);
  box->setObjectName("helpNote");
  box->setTextFormat(Qt::RichText);
  box->setWindowModality(Qt::NonModal);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->show();
}

void MainWindow::setPlotsPaused(bool paused) {
  for (LivePlot* p : plots_) p->setPaused(paused);
  if (pause_action_->isChecked() != paused) pause_action_->setChecked(paused);
}

void MainWindow::resetLayout() {
  restoreState(default_layout_);
  for (QDockWidget* d : findChildren<QDockWidget*>()) d->show();
  keepMachinePanelInView();
  log("layout reset");
}

void MainWindow::clearPlots() {
  for (LivePlot* p : plots_) p->clear();
  if (view_) view_->clearTrace();
  if (five_bar_view_) five_bar_view_->clearTrace();
  if (comparison_) comparison_->clearLive();
  previous_cycle_ = 0;
  last_time_ = -1.0;
  last_motion_time_ = 0.0;
}

void MainWindow::keepMachinePanelInView() {
  // The E-STOP lives there: the panel can be neither closed nor floated away, and no saved
  // layout hides it.
  for (QDockWidget* d : findChildren<QDockWidget*>()) {
    if (d->widget() != machine_) continue;
    d->setFeatures(QDockWidget::NoDockWidgetFeatures);
    d->toggleViewAction()->setEnabled(false);
    if (d->isFloating()) d->setFloating(false);
    d->show();
  }
}

MainWindow::~MainWindow() = default;

QString MainWindow::recordingText() const {
  return status_bar_->recordingText();
}

std::uint64_t MainWindow::samplesMissed() const {
  return missed_before_ + (telemetry_ ? telemetry_->missed() : 0);
}

bool MainWindow::startRecording(const QString& file) {
  if (!rt_.client()) {
    log("cannot record: not connected to nacelle-rt");
    return false;
  }
  try {
    recorder_.start(file.toStdString(), *rt_.client());
  } catch (const std::runtime_error& e) {
    log(QString("cannot record: %1").arg(e.what()));
    return false;
  }
  record_action_->setText("Stop &recording");
  status_bar_->setRecording(file);
  log(QString("recording to %1").arg(file));
  return true;
}

RecordingSummary MainWindow::stopRecording() {
  const RecordingSummary s = recorder_.stop();
  record_action_->setText("Start &recording…");
  status_bar_->setRecording(QString());
  log(QString("recording stopped: %1 samples (cycles %2–%3), %4 missed%5")
          .arg(s.samples)
          .arg(s.first_cycle)
          .arg(s.last_cycle)
          .arg(s.missed)
          .arg(s.write_error ? ", WRITE ERROR" : ""));
  return s;
}

void MainWindow::closeEvent(QCloseEvent* event) {
  jog_->stopJog();
  if (recorder_.recording()) stopRecording();
  QSettings settings("Nacelle", "nacelle");
  settings.setValue("geometry", saveGeometry());
  settings.setValue(layoutKey(), saveState());
  if (const QScreen* screen = this->screen(); screen != nullptr)
    settings.setValue("screen", screen->availableGeometry().size());
  event->accept();
}

void MainWindow::log(const QString& text) {
  appendEvent("[gui] " + text);
}

void MainWindow::appendEvent(const QString& line) {
  event_log_->append(line);
}

QString MainWindow::layoutKey() const {
  return dextar_ ? "layout-dextar" : "layout";  // the two robots have different docks
}

void MainWindow::onConnection(bool connected) {
  if (view_) view_->setConnected(connected);
  if (five_bar_view_) five_bar_view_->setConnected(connected);
  for (QWidget* w : {static_cast<QWidget*>(jog_), static_cast<QWidget*>(trajectory_),
                     static_cast<QWidget*>(strategy_), static_cast<QWidget*>(comparison_),
                     static_cast<QWidget*>(dextar_panel_), static_cast<QWidget*>(program_)})
    if (w) w->setEnabled(connected);
  if (connected && rt_.client()) {
    // Another nacelle-rt (a restart): its clock starts at 0, old samples mean nothing.
    if (rt_.rtPid() != shown_rt_pid_ && shown_rt_pid_ != 0) {
      clearPlots();
      // Its counters start at 0: rates over the old one's would be differences of strangers.
      status_bar_->forgetRt();
      log(QString("new nacelle-rt (pid %1): plots and path cleared").arg(rt_.rtPid()));
    }
    shown_rt_pid_ = rt_.rtPid();
    if (telemetry_) missed_before_ += telemetry_->missed();
    telemetry_.emplace(rt_.client()->telemetry(true));
    event_reader_.emplace(rt_.client()->events(true));
    previous_cycle_ = 0;
  } else {
    if (telemetry_) missed_before_ += telemetry_->missed();
    telemetry_.reset();
    event_reader_.reset();
    jog_->stopJog();
    if (recorder_.recording()) stopRecording();  // the segment is going away: keep what we have
  }
}

void MainWindow::drainTelemetry() {
  if (!telemetry_) return;
  link::TelemetrySample s;
  bool any = false, null_note = false;
  while (telemetry_->next(s)) {
    if (last_time_ >= 0.0 && s.time < last_time_) clearPlots();  // a clock that went back
    last_time_ = s.time;
    if (samples_ > 0 && previous_cycle_ != 0 && s.cycle != previous_cycle_ + 1) {
      // Missed samples: break every line instead of drawing across the hole.
      for (LivePlot* p : plots_) p->appendGap(s.time);
    }
    previous_cycle_ = s.cycle;
    ++samples_;
    any = true;
    if (s.state == static_cast<std::uint32_t>(link::MachineState::kMoving) ||
        s.state == static_cast<std::uint32_t>(link::MachineState::kStopping))
      last_motion_time_ = s.time;
    if (dextar_) {
      appendDextar(s);
      continue;
    }
    const double error[3] = {1e3 * s.error[0], 1e3 * s.error[1], units::degrees(s.error[2])};
    double null[4];
    const int k = static_cast<int>(s.strategy);
    for (int i = 0; i < 4; ++i) null[i] = s.strategy_null[k][i];
    forces_->append(s.time, s.applied);
    errors_->append(s.time, error);
    null_->append(s.time, null);
    null_note = k == 1;
    velocities_->append(s.time, s.x_dot);
    accelerations_->append(s.time, s.x_ddot);
    comparison_->addSample(s);
    if (program_) program_->addSample(s);
  }
  if (any) {
    last_ = s;
    if (view_) {
      view_->setFault(rt_.status().fault_drives, QString::fromUtf8(rt_.status().fault));
      view_->show(s);
    }
    if (five_bar_view_) {
      five_bar_view_->setZone(rt_.status().alpha * rt_.status().epsilon);
      five_bar_view_->show(s);
    }
    if (null_)
      null_->setNote(null_note ? "min-2 applied: 0 by definition (no null-space part)" : QString());
    // A second after the last motion the plots go to their rest rate.
    const bool resting = s.time - last_motion_time_ > 1.0;
    for (LivePlot* p : plots_) {
      p->setResting(resting);
      p->endBatch();
    }
    if (comparison_) comparison_->endBatch();
  }
  status_bar_->countFrame();
}

void MainWindow::appendDextar(const link::TelemetrySample& s) {
  const double torque[4] = {s.applied[0], s.applied[1], s.torque[0], s.torque[1]};
  const double error[2] = {units::degrees(s.joint_error[0]), units::degrees(s.joint_error[1])};
  const double singularity[2] = {s.delta, s.sigma};
  forces_->append(s.time, torque);
  errors_->append(s.time, error);
  singularity_->append(s.time, singularity);
  velocities_->append(s.time, s.x_dot);
  if (program_) program_->addSample(s);
}

void MainWindow::drainEvents() {
  if (!event_reader_) return;
  link::Event e;
  while (event_reader_->next(e)) {
    static const char* kLevel[] = {"info", "WARN", "ERROR"};
    appendEvent(QString("[rt %1 s] %2: %3")
                    .arg(e.time, 0, 'f', 3)
                    .arg(kLevel[static_cast<int>(e.level)], e.text));
  }
}

void MainWindow::updateStatusBar() {
  status_bar_->update(rt_, samples_, samplesMissed(), recorder_);
  // The connection line and Restart, on the same once-a-second rhythm as the status bar.
  if (rt_.connected() == connection_shown_ && connection_clock_.isValid() &&
      connection_clock_.elapsed() < 1000)
    return;
  connection_shown_ = rt_.connected();
  connection_clock_.start();
  const link::Status& s = rt_.status();
  // A machine in LinuxCNC's HAL (nacelle-hal, real drives) is not this console's to restart.
  const bool restartable = !rt_.connected() || rt_.rtProgram() == "nacelle-rt";
  if (restart_button_ != nullptr && restart_button_->isEnabled() != restartable) {
    restart_button_->setEnabled(restartable);
    restart_button_->setToolTip(restartable
                                    ? "Stop the nacelle-rt this console started and start a new one"
                                    : "The machine runs in LinuxCNC's HAL (nacelle-hal): stop it "
                                      "there, this console only attaches to it");
  }
  if (restart_action_ != nullptr) restart_action_->setEnabled(restartable);
  connection_->setText(
      rt_.connected() ? QString("<b>%1</b> · %2 pid %3 · %4 Hz · cycle %5")
                            .arg(rt_.options().name, rt_.rtProgram())
                            .arg(rt_.rtPid())
                            .arg(rt_.rate(), 0, 'f', 0)
                            .arg(s.cycle)
                      : QString("<b>%1</b>: <span style='color:#ef5350'>nacelle-rt LOST</span>")
                            .arg(rt_.options().name));
}

}  // namespace nacelle::ui
