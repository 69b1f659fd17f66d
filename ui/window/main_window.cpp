// SPDX-License-Identifier: GPL-3.0-or-later
#include "window/main_window.hpp"

#include <QActionGroup>
#include <QCloseEvent>
#include <QDockWidget>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>

#include "licence.hpp"
#include "link/link_names.hpp"
#include "model/telemetry_model.hpp"
#include "panels/jog_panel.hpp"
#include "panels/machine_panel.hpp"
#include "panels/program_panel.hpp"
#include "plots/live_plot.hpp"
#include "plots/plot_keys.hpp"
#include "plots/telemetry_plots.hpp"
#include "widgets/message_line.hpp"
#include "window/console_status_bar.hpp"
#include "window/direction_check_window.hpp"
#include "window/dock.hpp"
#include "window/estop_guard.hpp"
#include "window/event_log.hpp"
#include "window/key_jog.hpp"
#include "window/question.hpp"
#include "window/save_dialog.hpp"

namespace nacelle::ui {
namespace {

/// The first size of the window: what fits the screen, up to 1500 × 900.
QSize fittedSize(const QWidget* w) {
  const QScreen* screen = w->screen() != nullptr ? w->screen() : QGuiApplication::primaryScreen();
  if (screen == nullptr) return {1500, 900};
  const QRect free = screen->availableGeometry();
  return {std::min(1500, free.width() * 97 / 100), std::min(900, free.height() * 94 / 100)};
}

}  // namespace

MainWindow::MainWindow(RtConnection& rt, const archi::ArchiModel& model, QWidget* parent)
    : QMainWindow(parent), rt_(rt), telemetry_(new TelemetryModel(rt, this)) {
  setWindowTitle(QString("Nacelle — ARCHI (%1)").arg(rt.options().name));
  parts_ = layOutArchiConsole(*this, rt_, *telemetry_, model);
  buildShell();
}

MainWindow::MainWindow(RtConnection& rt, const five_bar::FiveBarModel& model, double torque_limit,
                       QWidget* parent, const control::FiveBarControlSettings* control)
    : QMainWindow(parent), rt_(rt), telemetry_(new TelemetryModel(rt, this)) {
  setWindowTitle(QString("Nacelle — DexTAR (%1)").arg(rt.options().name));
  parts_ = layOutDextarConsole(*this, rt_, *telemetry_, model, torque_limit, control);
  buildShell();
}

MainWindow::MainWindow(RtConnection& rt, const QString& robot, QWidget* parent)
    : QMainWindow(parent), rt_(rt), telemetry_(new TelemetryModel(rt, this)) {
  setWindowTitle(QString("Nacelle — %1 (%2)").arg(robot, rt.options().name));
  parts_ = layOutModuleConsole(*this, rt_, *telemetry_, robot);
  buildShell();
}

bool MainWindow::drivesOn() const {
  const link::MachineState state = rt_.status().state;
  return rt_.connected() && state != link::MachineState::kDisabled &&
         state != link::MachineState::kFault && state != link::MachineState::kEstop;
}

QString MainWindow::restartQuestionText() const {
  const QString state = QString::fromLatin1(link::stateName(rt_.status().state).data());
  if (rt_.startedRt())
    return QString(
               "The robot is %1. Restarting nacelle-rt stops it and switches the drives off. "
               "Restart?")
        .arg(state);
  return QString(
             "The robot is %1. This console did not start nacelle-rt '%2': reconnecting "
             "leaves it running, drives as they are; a motion this console started stops. "
             "Reconnect?")
      .arg(state, rt_.options().name);
}

void MainWindow::askRestart() {
  // One question at a time: a second Restart brings the open one forward.
  if (auto* open = findChild<QMessageBox*>("restartQuestion");
      open != nullptr && open->isVisible()) {
    open->raise();
    open->activateWindow();
    return;
  }
  if (!drivesOn()) {
    rt_.restart();
    return;
  }
  // The drives are on (perhaps moving): a restart drops them, a reconnect the motion this
  // console owns. Not without a word, and the word kept true while the question is open
  // (updateStatusBar).
  askQuestion(this, "restartQuestion",
              rt_.startedRt() ? "Restart nacelle-rt?" : "Reconnect to nacelle-rt?",
              restartQuestionText(), [this](bool yes) {
                if (yes) rt_.restart();
              });
}

void MainWindow::askQuit() {
  // One question at a time: a second Ctrl+Q brings the open one forward.
  if (auto* open = findChild<QMessageBox*>("quitQuestion"); open != nullptr && open->isVisible()) {
    open->raise();
    open->activateWindow();
    return;
  }
  // Quitting stops the robot as a restart does (a started nacelle-rt follows its console), or
  // at least the motion this console owns (an attached one's watchdog): asked like a restart.
  const QString ends = rt_.startedRt()
                           ? "Quitting stops the nacelle-rt this console started: the robot "
                             "stops and the drives switch off."
                           : "nacelle-rt goes on without this console; a motion this console "
                             "started stops.";
  askQuestion(
      this, "quitQuestion", "Quit Nacelle?",
      QString("The robot is %1. %2 Quit?").arg(link::stateName(rt_.status().state).data(), ends),
      [this](bool yes) {
        if (yes) closeWithoutAsking();
      });
}

void MainWindow::closeWithoutAsking() {
  close_confirmed_ = true;
  close();
}

void MainWindow::stopJogWhenHidden(QDockWidget* jog_dock) {
  // A tab over the Jog panel leaves it "visible" to Qt: the dock says when it goes out of
  // sight, and a jog never runs from a panel the operator cannot see.
  if (jog_dock == nullptr) return;  // a robot module's console has no jog panel
  connect(jog_dock, &QDockWidget::visibilityChanged, parts_.jog, [this](bool visible) {
    if (!visible) parts_.jog->stopJog();
  });
}

void MainWindow::buildShell() {
  stopJogWhenHidden(parts_.jog_dock);
  event_log_ = new EventLog(this);
  QDockWidget* events_dock = addDock(this, "Events", event_log_, Qt::BottomDockWidgetArea);

  // Connection: which nacelle-rt, its pid and rate, and a restart.
  QWidget* connection_box = parts_.connection_box;
  // The text wraps and the button sits under it: the left column is 270 px on a small screen.
  auto* connection_layout = new QVBoxLayout(connection_box);
  connection_layout->setContentsMargins(6, 2, 6, 2);
  connection_ = new QLabel(connection_box);
  connection_->setWordWrap(true);
  auto* restart = new QPushButton("Restart nacelle-rt", connection_box);
  restart->setToolTip("Stop the nacelle-rt this console started and start a new one");
  restart_button_ = restart;
  restart->setObjectName("restartButton");
  connect(restart, &QPushButton::clicked, this, &MainWindow::askRestart);
  connection_layout->addWidget(connection_);
  connection_layout->addWidget(restart, 0, Qt::AlignLeft);

  // The left column runs down to the status bar: the event log sits under the mechanism and
  // the plots, and the motion panels keep its height on a 768-pixel screen.
  setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
  // The connection and the machine take the height they need and no more: their docks are
  // capped, so the spare height goes to the motion panels under them.
  for (QWidget* fixed : {parts_.connection_box, static_cast<QWidget*>(parts_.machine)})
    for (QDockWidget* d : findChildren<QDockWidget*>())
      if (d->widget() == fixed || d->isAncestorOf(fixed))
        d->setMaximumHeight(fixed->sizeHint().height() +
                            2 * connection_->fontMetrics().lineSpacing() + 8);
  // The plots get as much width as the mechanism; the log a few lines.
  resizeDocks({parts_.plots_dock}, {620}, Qt::Horizontal);
  resizeDocks({events_dock}, {130}, Qt::Vertical);

  status_bar_ = new ConsoleStatusBar(statusBar(), this);

  buildFileAndMachineMenus();
  buildViewMenu();
  buildHelpMenu();
  buildMenuBarEstop();
  linkPlots();
  // E-stop on a press on either E-STOP's area and on Esc, whatever menu, pop-up or dialog is
  // open and whatever has the keyboard.
  estop_guard_ = new EstopGuard(
      {parts_.machine->estopButton(), menu_bar_estop_}, [this] { parts_.machine->estop(); }, this);
  // Every panel's message, whole, in the event log: a panel shows what fits its space.
  for (MessageLine* m : findChildren<MessageLine*>()) {
    if (!m->logged()) continue;
    connect(m, &MessageLine::said, this, [this, m](const QString& text) {
      QWidget* panel = m->parentWidget();
      log(QString("%1: %2").arg(panel != nullptr ? panelTitle(panel) : QString("console"), text));
    });
  }

  connect(&rt_, &RtConnection::connectionChanged, this, &MainWindow::onConnection);
  connect(telemetry_, &TelemetryModel::cleared, this, &MainWindow::onTelemetryCleared);
  connect(telemetry_, &TelemetryModel::recordingEnded, this, &MainWindow::showRecordingEnded);
  connect(&rt_, &RtConnection::message, this, &MainWindow::log);
  frame_ = new QTimer(this);
  frame_->setInterval(33);  // 30 Hz: plots and view
  connect(frame_, &QTimer::timeout, this, [this] {
    telemetry_->drain();  // every plot, panel and view draws from it now
    status_bar_->countFrame();
    drainEvents();
    updateStatusBar();
    emit frameDrawn();
  });
  frame_->start();
  // Ctrl + arrows, from anywhere.
  if (parts_.jog) new KeyJog(parts_.jog, this);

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
  // Restored at the first show, once the default layout is taken (showEvent).
  if (fits) saved_layout_ = settings.value(layoutKey()).toByteArray();
  keepMachinePanelInView();
  onConnection(rt_.connected());
}

void MainWindow::buildFileAndMachineMenus() {
  auto* file = menuBar()->addMenu("&File");
  file->addAction("Export force plot…", this, [this] {
    askSaveFile(this, "Export plot", "forces.png", "PNG (*.png);;PDF (*.pdf)",
                [this](const QString& name) { parts_.forces->exportImage(name); });
  });
  record_action_ =
      file->addAction("Start &recording…", QKeySequence(Qt::CTRL | Qt::Key_R), this, [this] {
        if (recorder().recording()) {
          stopRecording();
          return;
        }
        askSaveFile(this, "Record telemetry", "nacelle-telemetry.csv", "CSV (*.csv)",
                    [this](const QString& name) { startRecording(name); });
      });
  record_action_->setToolTip("Write every telemetry sample (2 kHz) to CSV; PlotJuggler opens it");
  // Ctrl+Q itself, not the platform's Quit (which is none without a desktop's theme): the key
  // that Help names, everywhere.
  file->addAction("&Quit", QKeySequence(Qt::CTRL | Qt::Key_Q), this, &QWidget::close);
  auto* machine = menuBar()->addMenu("&Machine");
  machine->addAction("E-stop (Esc)", parts_.machine,
                     &MachinePanel::estop);  // Esc: the shortcut below
  restart_action_ = machine->addAction("Restart nacelle-rt", this, &MainWindow::askRestart);
  restart_action_->setObjectName("restartAction");
  machine->addSeparator();
  // A newly wired robot's bring-up (README, "Running a real robot"), in its order.
  if (parts_.direction_check)
    machine->addAction("Direction check…", this, &MainWindow::openDirectionCheck)
        ->setObjectName("directionCheckAction");
  QAction* commissioning = parts_.machine->commissioningAction();
  commissioning->setObjectName("commissioningAction");
  machine->addAction(commissioning);
}

void MainWindow::linkPlots() {
  // One time axis down the stack: the same margins in every plot.
  LivePlot::alignTimeAxes(plots());
  new PlotKeys(pause_action_, plots(), this);
  // Paused plots share one time axis and one cursor: what one shows, all show.
  for (LivePlot* p : plots()) {
    connect(p, &LivePlot::timeRangeChanged, this, [this, p](double from, double to) {
      for (LivePlot* other : plots())
        if (other != p) other->setTimeRange(from, to);
    });
    connect(p, &LivePlot::cursorMoved, this, [this, p](double t) {
      for (LivePlot* other : plots())
        if (other != p) other->setCursorTime(t);
    });
  }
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
      for (LivePlot* p : plots()) p->setWindow(seconds);
    });
    a->setCheckable(true);
    a->setChecked(plots().front()->window() == seconds);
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

QString MainWindow::keyJogRows() const {
  // The keys of the robot's jog axes (KeyJog's), those it has.
  const char* keys[] = {"Ctrl + ← / →", "Ctrl + ↑ / ↓", "Ctrl + PgUp / PgDn"};
  const char* axes[] = {"x", "y", "θ"};
  QString rows;
  for (int axis = 0; axis < 3; ++axis)
    if (parts_.jog != nullptr && parts_.jog->hasAxis(axis))
      rows += QString("<tr><td><b>%1</b></td><td>jog %2 while held</td></tr>")
                  .arg(keys[axis], axes[axis]);
  return rows;
}

void MainWindow::buildHelpMenu() {
  auto* help = menuBar()->addMenu("&Help");
  help->addAction("&Keyboard shortcuts", QKeySequence::HelpContents, this, [this] {
    showNote("Keyboard shortcuts",
             "<table cellspacing=4>"
             "<tr><td><b>Esc</b></td><td>E-STOP, from anywhere in the console</td></tr>"
             "" + keyJogRows() +
                 "<tr><td><b>P</b></td><td>pause / resume the plots (with the pointer over "
                 "the plots, even while typing in a field; a click on a plot takes the "
                 "keyboard)</td></tr>"
                 "<tr><td><b>click a legend entry</b></td><td>hide / show that channel "
                 "(struck through while hidden)</td></tr>"
                 "<tr><td colspan=2>paused: wheel zooms, drag pans, Shift + drag zooms to a "
                 "box, double-click shows the whole window fitted to its data, the cursor "
                 "shows every value</td></tr>"
                 "<tr><td><b>Ctrl + R</b></td><td>start / stop recording</td></tr>"
                 "<tr><td><b>Ctrl + Q</b></td><td>quit, asking first while the drives are "
                 "on (a console-started nacelle-rt stops the robot)</td></tr>"
                 "</table>");
  });
  help->addAction("&About Nacelle", this, [this] { showNote("About Nacelle", aboutText()); });
}

void MainWindow::buildMenuBarEstop() {
  // The Machine panel's E-STOP sits under the menus: the View menu dropped over all of it but
  // a 95 px strip at 1366 × 768, and a press on the menu is the menu's. Menus drop below the
  // bar and context menus open below the pointer, so the bar's own row is out of their reach.
  QMenuBar* bar = menuBar();
  bar->setNativeMenuBar(false);  // a desktop's global menu bar would take the E-STOP away
  // A right-click on the bar opened the docks' menu in this row, over the E-STOP.
  bar->setContextMenuPolicy(Qt::PreventContextMenu);
  const int row = bar->sizeHint().height();
  // In a box of its own: the bar sizes a corner widget by its size hint, which a button's
  // fixed height leaves as it is and a box's follows.
  auto* corner = new QWidget(bar);
  auto* box = new QHBoxLayout(corner);
  box->setContentsMargins(0, 0, 0, 0);
  auto* estop = new QPushButton("E-STOP", corner);
  estop->setObjectName("menuBarEstop");
  estop->setStyleSheet(
      "QPushButton#menuBarEstop { background: #c62828; color: white; font-weight: bold;"
      " border: 2px solid #ffeb3b; border-radius: 3px; padding: 0px 64px; }"
      "QPushButton#menuBarEstop:pressed { background: #8e0000; }");
  estop->setToolTip(parts_.machine->estopButton()->toolTip());
  connect(estop, &QPushButton::clicked, parts_.machine, &MachinePanel::estop);
  box->addWidget(estop);
  bar->setCornerWidget(corner, Qt::TopRightCorner);
  // As tall as the bar holds without growing, so that nothing under it moves: the bar's
  // margins around a corner widget are its style's, measured with the E-STOP a row tall.
  estop->setFixedHeight(row);
  estop->setFixedHeight(row - (bar->sizeHint().height() - row));
  menu_bar_estop_ = estop;
}

QString MainWindow::aboutText() const {
  return QString(
             "<b>Nacelle %1</b> — operator console for %2<br>"
             "Qt %3 (built with %4)<br>"
             "shared-memory link ABI %5; nacelle-rt: %6<br><br>" NACELLE_COPYRIGHT
             "<br>Licence GPL-3.0-or-later: you may change and "
             "redistribute it under its terms (see LICENSE). There is NO WARRANTY, to the "
             "extent permitted by law. Plots: QCustomPlot (GPL-3.0-or-later).")
      .arg(NACELLE_VERSION, parts_.title, qVersion(), QT_VERSION_STR)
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

void MainWindow::openDirectionCheck() {
  const bool first = direction_check_ == nullptr;
  if (first) direction_check_ = new DirectionCheckWindow(rt_, *telemetry_, parts_.terms, this);
  direction_check_->show();
  // Centred on the window it covered the edge of the Machine panel's E-STOP at 1366 × 768: it
  // opens beside it, where the screen has room (later the operator places it).
  const QPushButton* estop = parts_.machine->estopButton();
  const QRect estop_area(estop->mapToGlobal(QPoint(0, 0)), estop->size());
  const QScreen* screen = direction_check_->screen();
  if (first && screen != nullptr && direction_check_->frameGeometry().intersects(estop_area)) {
    const int left = estop_area.right() + 12;
    if (left + direction_check_->frameGeometry().width() <= screen->availableGeometry().right())
      direction_check_->move(left, direction_check_->frameGeometry().top());
  }
  direction_check_->raise();
  direction_check_->activateWindow();
}

void MainWindow::setPlotsPaused(bool paused) {
  for (LivePlot* p : plots()) p->setPaused(paused);
  if (pause_action_->isChecked() != paused) pause_action_->setChecked(paused);
}

void MainWindow::showEvent(QShowEvent* event) {
  // What View → Reset layout returns to: the docks as laid out for the window's first size,
  // not as they stood before it had one (its E-STOP came back 15 px higher than at start).
  // The layout is already laid out here, not yet drawn.
  if (!default_taken_) {
    default_taken_ = true;
    default_layout_ = saveState();
    if (!saved_layout_.isEmpty()) restoreState(saved_layout_);
    saved_layout_.clear();
    keepMachinePanelInView();
  }
  QMainWindow::showEvent(event);
}

void MainWindow::resetLayout() {
  restoreState(default_layout_);
  for (QDockWidget* d : findChildren<QDockWidget*>()) d->show();
  keepMachinePanelInView();
  log("layout reset");
}

void MainWindow::keepMachinePanelInView() {
  // The E-STOP lives there: the panel can be neither closed nor floated away, and no saved
  // layout hides it.
  for (QDockWidget* d : findChildren<QDockWidget*>()) {
    if (d->widget() != parts_.machine) continue;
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

std::uint64_t MainWindow::samplesShown() const {
  return telemetry_->shown();
}

std::uint64_t MainWindow::samplesMissed() const {
  return telemetry_->missed();
}

const link::TelemetrySample& MainWindow::lastSample() const {
  return telemetry_->last();
}

double MainWindow::lastValue(std::string_view name) const {
  return telemetry_->value(telemetry_->last(), name);
}

const std::vector<LivePlot*>& MainWindow::plots() const {
  return parts_.plots->plots();
}

TelemetryRecorder& MainWindow::recorder() {
  return telemetry_->recorder();
}

bool MainWindow::startRecording(const QString& file) {
  if (!rt_.client()) {
    log("cannot record: not connected to nacelle-rt");
    return false;
  }
  try {
    recorder().start(file.toStdString(), *rt_.client());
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
  const RecordingSummary s = recorder().stop();
  showRecordingEnded(s);
  return s;
}

void MainWindow::showRecordingEnded(const RecordingSummary& s) {
  record_action_->setText("Start &recording…");
  status_bar_->setRecording(QString());
  log(QString("recording stopped: %1 samples (cycles %2–%3), %4 missed%5")
          .arg(s.samples)
          .arg(s.first_cycle)
          .arg(s.last_cycle)
          .arg(s.missed)
          .arg(s.write_error ? ", WRITE ERROR" : ""));
}

void MainWindow::closeEvent(QCloseEvent* event) {
  // Quit (Ctrl+Q) and the window's close button alike.
  if (!close_confirmed_ && drivesOn()) {
    event->ignore();
    askQuit();
    return;
  }
  if (parts_.jog) parts_.jog->stopJog();
  if (recorder().recording()) stopRecording();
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
  // The robots have different docks; ARCHI's key is the first console's.
  return parts_.robot == "archi" ? QString("layout") : "layout-" + parts_.robot;
}

void MainWindow::onConnection(bool connected) {
  if (parts_.view_connected) parts_.view_connected(connected);
  for (QWidget* w : parts_.robot_panels) w->setEnabled(connected);
  for (QWidget* w : {static_cast<QWidget*>(parts_.jog), static_cast<QWidget*>(parts_.program)})
    if (w) w->setEnabled(connected);
  if (connected && rt_.client()) {
    event_reader_.emplace(rt_.client()->events(true));
  } else {
    event_reader_.reset();  // the segment is going away (a recording was stopped by the model)
    if (parts_.jog) parts_.jog->stopJog();
  }
}

void MainWindow::onTelemetryCleared(bool new_rt) {
  if (!new_rt) return;  // a clock that went back: the plots and traces forgot, nothing to say
  // Its counters start at 0: rates over the old one's would be differences of strangers.
  status_bar_->forgetRt();
  log(QString("new nacelle-rt (pid %1): plots and path cleared").arg(rt_.rtPid()));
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
  status_bar_->update(rt_, *telemetry_);
  // An open Restart question says the state as it is now, not as it was when it opened (an
  // e-stop may have latched since).
  if (auto* question = findChild<QMessageBox*>("restartQuestion");
      question != nullptr && question->isVisible()) {
    const QString text = restartQuestionText();
    if (question->text() != text) question->setText(text);
  }
  // The connection line and Restart, on the same once-a-second rhythm as the status bar.
  if (rt_.connected() == connection_shown_ && connection_clock_.isValid() &&
      connection_clock_.elapsed() < 1000)
    return;
  connection_shown_ = rt_.connected();
  connection_clock_.start();
  const link::Status& s = rt_.status();
  // A machine in LinuxCNC's HAL (nacelle-hal, real drives) is not this console's to restart.
  const bool restartable = !rt_.connected() || rt_.rtProgram() == "nacelle-rt";
  // What the button does, said on it: a nacelle-rt this console started is restarted, one it
  // attached to (--attach, or found running) is only reconnected to.
  const bool started = !rt_.options().attach_only && (rt_.startedRt() || !rt_.connected());
  const QString what = started ? "Restart nacelle-rt" : "Reconnect to nacelle-rt";
  const QString tip =
      !restartable ? "The machine runs in LinuxCNC's HAL (nacelle-hal): stop it there, this "
                     "console only attaches to it"
      : started    ? "Stop the nacelle-rt this console started and start a new one"
                   : "This console did not start this nacelle-rt: attach to it again, leaving it "
                     "running";
  if (restart_button_ != nullptr) {
    restart_button_->setEnabled(restartable);
    if (restart_button_->text() != what) restart_button_->setText(what);
    restart_button_->setToolTip(tip);
  }
  if (restart_action_ != nullptr) {
    restart_action_->setEnabled(restartable);
    restart_action_->setText(what);
    restart_action_->setToolTip(tip);
  }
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
