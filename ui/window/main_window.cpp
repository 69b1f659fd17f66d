#include "window/main_window.hpp"

#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QLabel>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QSettings>
#include <QShortcut>
#include <QSplitter>
#include <QStatusBar>
#include <QTimer>
#include <cmath>

#include "link/link_names.hpp"
#include "panels/jog_panel.hpp"
#include "panels/machine_panel.hpp"
#include "panels/strategy_panel.hpp"
#include "panels/trajectory_panel.hpp"
#include "plots/live_plot.hpp"
#include "view/mechanism_view.hpp"

namespace nacelle::ui {
namespace {

const QColor kDrive[4] = {QColor(79, 195, 247), QColor(239, 83, 80), QColor(102, 187, 106),
                          QColor(206, 147, 216)};
const QColor kAxis[3] = {QColor(79, 195, 247), QColor(239, 83, 80), QColor(230, 230, 230)};

QDockWidget* dock(QMainWindow* window, const QString& title, QWidget* content,
                  Qt::DockWidgetArea area) {
  auto* d = new QDockWidget(title, window);
  d->setObjectName(title);
  d->setWidget(content);
  window->addDockWidget(area, d);
  return d;
}

}  // namespace

MainWindow::MainWindow(RtConnection& rt, const archi::ArchiModel& model, QWidget* parent)
    : QMainWindow(parent), rt_(rt) {
  setWindowTitle(QString("Nacelle — ARCHI (%1)").arg(rt.options().name));
  view_ = new MechanismView(model, this);
  setCentralWidget(view_);

  machine_ = new MachinePanel(rt_, this);
  jog_ = new JogPanel(rt_, this);
  trajectory_ = new TrajectoryPanel(rt_, this);
  strategy_ = new StrategyPanel(rt_, this);
  dock(this, "Machine", machine_, Qt::LeftDockWidgetArea);
  QDockWidget* trajectory_dock = dock(this, "Trajectory", trajectory_, Qt::LeftDockWidgetArea);
  QDockWidget* jog_dock = dock(this, "Jog", jog_, Qt::LeftDockWidgetArea);
  QDockWidget* strategy_dock = dock(this, "Strategy", strategy_, Qt::LeftDockWidgetArea);
  tabifyDockWidget(trajectory_dock, jog_dock);
  tabifyDockWidget(jog_dock, strategy_dock);
  trajectory_dock->raise();

  forces_ = new LivePlot(
      "drive force", "N",
      {{"F1", kDrive[0]}, {"F2", kDrive[1]}, {"F3", kDrive[2]}, {"F4", kDrive[3]}}, this);
  errors_ = new LivePlot("tracking error", "mm, mm, deg",
                         {{"x", kAxis[0]}, {"y", kAxis[1]}, {"θ", kAxis[2]}}, this);
  null_ = new LivePlot("null-space projection", "N",
                       {{"n1", kDrive[0]}, {"n2", kDrive[1]}, {"n3", kDrive[2]}, {"n4", kDrive[3]}},
                       this);
  velocities_ = new LivePlot("velocity", "m/s, m/s, rad/s",
                             {{"ẋ", kAxis[0]}, {"ẏ", kAxis[1]}, {"θ̇", kAxis[2]}}, this);
  auto* plots = new QSplitter(Qt::Vertical, this);
  for (LivePlot* p : {forces_, errors_, null_, velocities_}) plots->addWidget(p);
  QDockWidget* plots_dock = dock(this, "Plots", plots, Qt::RightDockWidgetArea);

  events_ = new QPlainTextEdit(this);
  events_->setReadOnly(true);
  events_->setMaximumBlockCount(2000);
  QDockWidget* events_dock = dock(this, "Events", events_, Qt::BottomDockWidgetArea);
  // The plots get as much width as the mechanism; the log a few lines.
  resizeDocks({plots_dock}, {620}, Qt::Horizontal);
  resizeDocks({events_dock}, {130}, Qt::Vertical);

  status_state_ = new QLabel(this);
  status_loop_ = new QLabel(this);
  status_samples_ = new QLabel(this);
  status_fps_ = new QLabel(this);
  status_loop_->setToolTip("nacelle-rt's loop: rate, wake-up latency p99, overruns");
  status_samples_->setToolTip("Telemetry samples shown and missed by this window");
  for (QLabel* l : {status_state_, status_loop_, status_samples_, status_fps_})
    statusBar()->addPermanentWidget(l);

  auto* file = menuBar()->addMenu("&File");
  file->addAction("Export force plot…", this, [this] {
    const QString name =
        QFileDialog::getSaveFileName(this, "Export plot", "forces.png", "PNG (*.png);;PDF (*.pdf)");
    if (!name.isEmpty()) forces_->exportImage(name);
  });
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);
  auto* machine = menuBar()->addMenu("&Machine");
  machine->addAction("E-stop (Esc)", machine_, &MachinePanel::estop);  // Esc: the shortcut below
  machine->addAction("Restart nacelle-rt", this, [this] { rt_.restart(); });
  auto* view = menuBar()->addMenu("&View");
  view->addAction("Pause plots", QKeySequence(Qt::Key_P), this, [this] {
    for (LivePlot* p : {forces_, errors_, null_, velocities_}) p->setPaused(!p->paused());
  });
  // E-stop on Esc from anywhere in the window, even while a spin box has the focus.
  auto* estop = new QShortcut(QKeySequence(Qt::Key_Escape), this);
  estop->setContext(Qt::ApplicationShortcut);
  connect(estop, &QShortcut::activated, machine_, &MachinePanel::estop);

  connect(&rt_, &RtConnection::connectionChanged, this, &MainWindow::onConnection);
  connect(&rt_, &RtConnection::message, this, &MainWindow::log);
  frame_ = new QTimer(this);
  frame_->setInterval(33);  // 30 Hz: plots and view
  connect(frame_, &QTimer::timeout, this, [this] {
    drainTelemetry();
    drainEvents();
    updateStatusBar();
  });
  frame_->start();
  fps_clock_.start();

  QSettings settings("Nacelle", "nacelle");
  restoreGeometry(settings.value("geometry").toByteArray());
  restoreState(settings.value("layout").toByteArray());
  onConnection(rt_.connected());
}

MainWindow::~MainWindow() = default;

std::uint64_t MainWindow::samplesMissed() const {
  return missed_before_ + (telemetry_ ? telemetry_->missed() : 0);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  jog_->stopJog();
  QSettings settings("Nacelle", "nacelle");
  settings.setValue("geometry", saveGeometry());
  settings.setValue("layout", saveState());
  event->accept();
}

void MainWindow::log(const QString& text) {
  events_->appendPlainText("[gui] " + text);
}

void MainWindow::onConnection(bool connected) {
  view_->setConnected(connected);
  for (QWidget* w : {static_cast<QWidget*>(jog_), static_cast<QWidget*>(trajectory_),
                     static_cast<QWidget*>(strategy_)})
    w->setEnabled(connected);
  if (connected && rt_.client()) {
    if (telemetry_) missed_before_ += telemetry_->missed();
    telemetry_.emplace(rt_.client()->telemetry(true));
    event_reader_.emplace(rt_.client()->events(true));
    previous_cycle_ = 0;
  } else {
    if (telemetry_) missed_before_ += telemetry_->missed();
    telemetry_.reset();
    event_reader_.reset();
    jog_->stopJog();
  }
}

void MainWindow::drainTelemetry() {
  if (!telemetry_) return;
  link::TelemetrySample s;
  bool any = false;
  while (telemetry_->next(s)) {
    if (samples_ > 0 && previous_cycle_ != 0 && s.cycle != previous_cycle_ + 1) {
      // Missed samples: break every line instead of drawing across the hole.
      for (LivePlot* p : {forces_, errors_, null_, velocities_}) p->appendGap(s.time);
    }
    previous_cycle_ = s.cycle;
    const double error[3] = {1e3 * s.error[0], 1e3 * s.error[1], s.error[2] * 180.0 / M_PI};
    double null[4];
    const int k = static_cast<int>(s.strategy);
    for (int i = 0; i < 4; ++i) null[i] = s.strategy_null[k][i];
    forces_->append(s.time, s.applied);
    errors_->append(s.time, error);
    null_->append(s.time, null);
    velocities_->append(s.time, s.x_dot);
    ++samples_;
    any = true;
  }
  if (any) {
    last_ = s;
    view_->show(s);
    for (LivePlot* p : {forces_, errors_, null_, velocities_}) p->endBatch();
  }
  ++frames_;
}

void MainWindow::drainEvents() {
  if (!event_reader_) return;
  link::Event e;
  while (event_reader_->next(e)) {
    static const char* kLevel[] = {"info", "WARN", "ERROR"};
    events_->appendPlainText(QString("[rt %1 s] %2: %3")
                                 .arg(e.time, 0, 'f', 3)
                                 .arg(kLevel[static_cast<int>(e.level)], e.text));
  }
}

void MainWindow::updateStatusBar() {
  if (fps_clock_.elapsed() > 1000) {
    fps_ = 1000.0 * frames_ / static_cast<double>(fps_clock_.restart());
    frames_ = 0;
  }
  const link::Status& s = rt_.status();
  status_state_->setText(
      rt_.connected()
          ? QString("RT %1 (pid %2)").arg(link::stateName(s.state).data()).arg(rt_.rtPid())
          : QString("RT LOST"));
  status_state_->setStyleSheet(rt_.connected() ? "" : "color: #ef5350; font-weight: bold;");
  status_loop_->setText(QString("%1 Hz, latency p99 %2 µs, %3 overruns")
                            .arg(rt_.rate(), 0, 'f', 0)
                            .arg(s.wake_latency.p99, 0, 'f', 1)
                            .arg(s.overruns));
  status_samples_->setText(QString("%1 samples, %2 missed").arg(samples_).arg(samplesMissed()));
  status_fps_->setText(QString("%1 fps").arg(fps_, 0, 'f', 0));
}

}  // namespace nacelle::ui
