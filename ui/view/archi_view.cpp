// SPDX-License-Identifier: GPL-3.0-or-later
#include "view/archi_view.hpp"

#include <QFontMetricsF>
#include <QPainter>
#include <algorithm>
#include <cmath>

#include "units/angles.hpp"

namespace nacelle::ui {
namespace {

constexpr std::size_t kTraceLength = 600;  // samples kept (~10 s at the 60 Hz view rate)
// Drives 1, 2 ride one rail, 3, 4 another above it (the planar model puts them on one line;
// drawn apart, by a line of text and more, so each drive's number sits under its own carriage).
constexpr bool kUpperRail[4] = {false, false, true, true};
// Half a force gauge (px) stands for the drive's whole force limit: 120 N of 750 N is then
// 13 px, enough to see and to compare with its neighbours.
constexpr double kHalfTrack = 80.0;
// Rows of gauges kept free above the rails: the two drives of a side always share columns,
// and in a narrow view all four may.
constexpr int kGaugeRows = 4;
// The ring around a faulted carriage (px); the gauges start above it.
constexpr double kRingRadius = 13.0;
// A goal this close to the target is where the robot already goes: no preview.
constexpr double kGoalSameXy = 5e-4, kGoalSameTheta = 5e-4;

/// Green at rest, yellow at half the force limit, red at the limit.
QColor forceColour(double share) {
  const int s = static_cast<int>(255.0 * std::clamp(share, 0.0, 1.0));
  return s < 128 ? QColor(80 + s * 150 / 128, 200, 80)
                 : QColor(230, 200 - (s - 128) * 160 / 127, 60);
}

/// "F2 −300 N": a true minus sign, and whole newtons (the gauge shows the fraction).
QString forceText(int drive, double force) {
  const long newtons = std::lround(force);
  return QString("F%1 %2%3 N")
      .arg(drive + 1)
      .arg(newtons < 0 ? QStringLiteral("\u2212") : QString())
      .arg(std::abs(newtons));
}

}  // namespace

ArchiView::ArchiView(const archi::ArchiModel& model, QWidget* parent)
    : QWidget(parent), model_(model) {
  setAutoFillBackground(false);
  // A click on the view takes the keyboard from a text field: the console's keys work again.
  setFocusPolicy(Qt::ClickFocus);
  trace_screen_.reserve(static_cast<qsizetype>(kTraceLength));
  setToolTip(
      "ARCHI seen from above: rails and strokes, carriages, arms and nacelle (solid), target "
      "pose (yellow dashes), goal of the next move (violet dots), recent path.\n"
      "Force gauges above the rails: the centre tick is 0 N, the ends ± the drive's limit; a "
      "bar to the right pushes its carriage towards +x. Green, yellow, red by share of the "
      "limit.\nA drive in red is the one the latched fault concerns.");
}

std::array<long, 16> ArchiView::drawnFigures(const telemetry::ArchiRecord& s) {
  // At the resolution of the pose line under the view (0.1 mm, 0.01°) and the gauges' whole
  // newtons: finer than a pixel of any window, coarser than the encoders' noise at rest.
  std::array<long, 16> f{};
  std::size_t k = 0;
  for (int i = 0; i < 2; ++i) {
    f[k++] = std::lround(1e4 * s.x[i]);
    f[k++] = std::lround(1e4 * s.x_desired[i]);
  }
  f[k++] = std::lround(1e2 * units::degrees(s.x[2]));
  f[k++] = std::lround(1e2 * units::degrees(s.x_desired[2]));
  for (int i = 0; i < 4; ++i) {
    f[k++] = std::lround(1e4 * s.q[i]);
    f[k++] = std::lround(s.applied[i]);
  }
  return f;
}

void ArchiView::show(const telemetry::ArchiRecord& sample, double time) {
  // A clock that went back is a new nacelle-rt: the old path is not this one's.
  const bool new_rt = have_sample_ && time < time_;
  if (new_rt) trace_.clear();
  const std::array<long, 16> figures = drawnFigures(sample);
  sample_ = sample;
  time_ = time;
  // A robot at rest draws the same picture frame after frame: no repaint, and no point added
  // to the path where the last one is.
  if (have_sample_ && !new_rt && figures == drawn_figures_) return;
  have_sample_ = true;
  drawn_figures_ = figures;
  trace_.emplace_back(sample.x[0], sample.x[1]);
  while (trace_.size() > kTraceLength) trace_.pop_front();
  update();
}

void ArchiView::setConnected(bool connected) {
  connected_ = connected;
  update();
}

void ArchiView::setFault(std::uint32_t fault_drives, const QString& text) {
  if (fault_drives == fault_drives_ && text == fault_text_) return;
  fault_drives_ = fault_drives;
  fault_text_ = text;
  update();
}

void ArchiView::setGoalPreview(double x, double y, double theta) {
  has_goal_ = true;
  goal_[0] = x;
  goal_[1] = y;
  goal_[2] = theta;
  update();
}

void ArchiView::clearGoalPreview() {
  has_goal_ = false;
  update();
}

void ArchiView::setProgramPath(const std::vector<QPointF>& points, int current) {
  program_path_ = points;
  program_current_ = current;
  update();
}

void ArchiView::clearTrace() {
  trace_.clear();
  update();
}

std::vector<QRectF> ArchiView::labelRects() const {
  return {labels_.begin(), labels_.begin() + static_cast<std::ptrdiff_t>(label_count_)};
}

QPointF ArchiView::toScreen(double x, double y) const {
  return {origin_.x() + scale_ * x, origin_.y() - scale_ * y};
}

QRectF ArchiView::place(QRectF r, double step) {
  // A handful of tries is enough for four drives; past them, overlap beats an endless loop.
  for (int attempt = 0; attempt < 8; ++attempt) {
    const auto taken = [&](const QRectF& other) { return other.intersects(r); };
    if (std::none_of(labels_.begin(), labels_.begin() + static_cast<std::ptrdiff_t>(label_count_),
                     taken))
      break;
    r.translate(0.0, step);
  }
  if (label_count_ < kMaxLabels) labels_[label_count_++] = r;
  return r;
}

/// What every part of one paint shares.
struct ArchiView::Frame {
  QPainter& p;
  QFontMetricsF metrics;
  double line, row, rail_gap;
  QColor text_colour, fault_colour;
};

bool ArchiView::faulted(int drive) const {
  return (fault_drives_ >> drive) & 1u;
}

double ArchiView::railY(const Frame& f, int drive) const {
  return origin_.y() - (kUpperRail[drive] ? f.rail_gap : 0.0);
}

namespace {
/// The nacelle's joint points (world, m) for a pose [x, y, θ], half width `d` apart from C.
std::pair<QPointF, QPointF> jointPoints(const double* pose, double d) {
  const double c = std::cos(pose[2]), sn = std::sin(pose[2]);
  return {QPointF(pose[0] - d * c, pose[1] - d * sn), QPointF(pose[0] + d * c, pose[1] + d * sn)};
}
}  // namespace

void ArchiView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.fillRect(rect(), QColor(24, 26, 30));
  label_count_ = 0;
  goal_shown_ = false;
  const QFontMetricsF metrics(font());
  const double line = metrics.height();
  Frame f{painter,      metrics, line, line + 3, std::max(28.0, line + 14), QColor(200, 204, 210),
          faultColour()};
  double x_min = 0.0, x_max = 0.0;
  layOut(f, x_min, x_max);
  drawWorkspaceBand(f, x_min, x_max);
  drawRails(f);
  drawStatusLine(f);
  if (!have_sample_) {
    f.p.setPen(QColor(200, 200, 200));
    f.p.drawText(rect(), Qt::AlignCenter, connected_ ? "waiting for telemetry" : "no nacelle-rt");
    return;
  }
  drawPaths(f);
  drawTarget(f);
  const QPointF goal_centre = drawGoal(f);
  drawArmsAndNacelle(f);
  drawForceGauges(f);
  drawDriveNumbers(f);
  if (goal_shown_) drawGoalLabel(f, goal_centre);
  drawPoseLine(f);
}

void ArchiView::layOut(const Frame& f, double& x_min, double& x_max) {
  // World window: the strokes in x, from just above the rails to the arms' reach in y, below
  // the upper rail and the rows of force gauges, above two lines of text.
  x_min = 1e9;
  x_max = -1e9;
  for (const auto& d : model_.drives) {
    x_min = std::min(x_min, d.stroke_min);
    x_max = std::max(x_max, d.stroke_max);
  }
  x_min -= 0.1;
  x_max += 0.1;
  const double y_top = 0.02, y_bottom = -model_.arm_length - 0.05;
  const double band = kGaugeRows * f.row + kRingRadius + 6 + f.rail_gap, below = 2 * f.line + 10;
  const double usable = std::max(50.0, height() - band - below);
  scale_ = std::min(width() / (x_max - x_min), usable / (y_top - y_bottom));
  origin_ = QPointF((width() - scale_ * (x_max - x_min)) / 2 - scale_ * x_min,
                    band + (usable - scale_ * (y_top - y_bottom)) / 2 + scale_ * y_top);
}

void ArchiView::drawWorkspaceBand(Frame& f, double x_min, double x_max) {
  // Reachable band: between the singularity margins of the arms.
  const double y_flat = -model_.arm_length * std::sin(model_.min_arm_angle);
  const double y_vertical = -model_.arm_length * std::sin(model_.max_arm_angle);
  f.p.fillRect(QRectF(toScreen(x_min, y_flat), toScreen(x_max, y_vertical)), QColor(40, 48, 58));
  f.p.setPen(QColor(120, 130, 140));
  const QString band_text = QStringLiteral("arm margins: workspace band");
  const QRectF band_label =
      place(QRectF(toScreen(x_min + 0.02, y_vertical) + QPointF(4, 2),
                   QSizeF(f.metrics.horizontalAdvance(band_text) + 2, f.line)),
            f.line);
  f.p.drawText(band_label, Qt::AlignLeft | Qt::AlignVCenter, band_text);
}

void ArchiView::drawRails(Frame& f) {
  // Rails and strokes; a faulted drive's in red.
  for (int i = 0; i < 4; ++i) {
    const auto& d = model_.drives[static_cast<std::size_t>(i)];
    f.p.setPen(
        QPen(faulted(i) ? f.fault_colour : QColor(90, 96, 104), 5, Qt::SolidLine, Qt::FlatCap));
    f.p.drawLine(QPointF(toScreen(d.stroke_min, 0.0).x(), railY(f, i)),
                 QPointF(toScreen(d.stroke_max, 0.0).x(), railY(f, i)));
  }
}

void ArchiView::drawStatusLine(Frame& f) {
  // Bottom lines: what is wrong (above), the pose (below).
  QString status;
  if (!connected_ && have_sample_) status = QStringLiteral("nacelle-rt LOST: last known pose");
  if (fault_drives_ != 0 || !fault_text_.isEmpty()) {
    QString drives;
    for (int i = 0; i < 4; ++i)
      if (faulted(i)) drives += (drives.isEmpty() ? " drive " : ", ") + QString::number(i + 1);
    if (!status.isEmpty()) status += QStringLiteral("  ·  ");
    status += "FAULT" + drives + (fault_text_.isEmpty() ? QString() : ": " + fault_text_);
  }
  if (!status.isEmpty()) {
    QFont bold = font();
    bold.setBold(true);
    f.p.setFont(bold);
    f.p.setPen(f.fault_colour);
    // Cut at the right edge with an ellipsis: the fault's text is in the machine panel too.
    f.p.drawText(QRectF(10, height() - 2 * f.line - 8, width() - 20, f.line),
                 Qt::AlignLeft | Qt::AlignVCenter,
                 QFontMetricsF(bold).elidedText(status, Qt::ElideRight, width() - 20));
    f.p.setFont(font());
  }
}

void ArchiView::drawPaths(Frame& f) {
  // Path of C.
  if (trace_.size() > 1) {
    trace_screen_.clear();  // keeps its capacity
    for (const QPointF& c : trace_) trace_screen_.append(toScreen(c.x(), c.y()));
    f.p.setPen(QPen(QColor(90, 160, 220, 160), 1.5));
    f.p.drawPolyline(trace_screen_);
  }

  // A program's path: dashed from goal to goal, numbered, the goal under way brighter.
  if (program_path_.size() > 1) {
    f.p.setPen(QPen(QColor(255, 213, 79, 170), 1.5, Qt::DashLine));
    for (std::size_t k = 1; k < program_path_.size(); ++k)
      f.p.drawLine(toScreen(program_path_[k - 1].x(), program_path_[k - 1].y()),
                   toScreen(program_path_[k].x(), program_path_[k].y()));
    for (std::size_t k = 1; k < program_path_.size(); ++k) {
      const QPointF at = toScreen(program_path_[k].x(), program_path_[k].y());
      const bool current = static_cast<int>(k) == program_current_;
      f.p.setPen(Qt::NoPen);
      f.p.setBrush(current ? QColor(255, 213, 79) : QColor(255, 213, 79, 120));
      f.p.drawEllipse(at, current ? 4.5 : 3.0, current ? 4.5 : 3.0);
    }
  }
}

/// The setpoint, as a dashed ghost of the nacelle.
void ArchiView::drawTarget(Frame& f) {
  const auto [g12, g34] = jointPoints(sample_.x_desired, model_.nacelle_half_width);
  f.p.setPen(QPen(QColor(220, 220, 120), 2, Qt::DashLine));
  f.p.drawLine(toScreen(g12.x(), g12.y()), toScreen(g34.x(), g34.y()));
}

QPointF ArchiView::drawGoal(Frame& f) {
  const telemetry::ArchiRecord& s = sample_;
  // Goal of the next move: a dotted outline of the nacelle where it would end, unless the
  // target is there already (the move ran, or nothing was changed).
  QPointF goal_centre;
  goal_shown_ = has_goal_ &&
                (std::hypot(goal_[0] - s.x_desired[0], goal_[1] - s.x_desired[1]) > kGoalSameXy ||
                 std::abs(goal_[2] - s.x_desired[2]) > kGoalSameTheta);
  if (goal_shown_) {
    const auto [j12, j34] = jointPoints(goal_, model_.nacelle_half_width);
    const QPointF a = toScreen(j12.x(), j12.y()), b = toScreen(j34.x(), j34.y());
    const QPointF along = b - a;
    const double length = std::max(1.0, std::hypot(along.x(), along.y()));
    const QPointF u = along / length, n(-u.y(), u.x());
    constexpr double kHalfThick = 7.0, kOverhang = 5.0;
    const QPointF outline[5] = {
        a - kOverhang * u + kHalfThick * n, b + kOverhang * u + kHalfThick * n,
        b + kOverhang * u - kHalfThick * n, a - kOverhang * u - kHalfThick * n,
        a - kOverhang * u + kHalfThick * n};
    f.p.setPen(QPen(goalColour(), 2, Qt::DotLine));
    f.p.setBrush(Qt::NoBrush);
    f.p.drawPolyline(outline, 5);
    goal_centre = toScreen(goal_[0], goal_[1]);
    f.p.setPen(QPen(goalColour(), 1.5));
    f.p.drawLine(goal_centre - QPointF(5, 5), goal_centre + QPointF(5, 5));
    f.p.drawLine(goal_centre - QPointF(5, -5), goal_centre + QPointF(5, -5));
  }

  return goal_centre;
}

void ArchiView::drawArmsAndNacelle(Frame& f) {
  const telemetry::ArchiRecord& s = sample_;
  // Arms and carriages; the faulted drive's in red, ringed.
  const auto [b12, b34] = jointPoints(s.x, model_.nacelle_half_width);
  const QPointF joint[4] = {b12, b12, b34, b34};
  for (int i = 0; i < 4; ++i) {
    const QPointF carriage(toScreen(s.q[i], 0.0).x(), railY(f, i));
    carriages_[static_cast<std::size_t>(i)] = carriage;
    const bool bad = faulted(i);
    f.p.setPen(QPen(bad ? f.fault_colour : QColor(170, 176, 186), bad ? 3 : 2));
    f.p.drawLine(carriage, toScreen(joint[i].x(), joint[i].y()));
    f.p.setPen(Qt::NoPen);
    f.p.setBrush(bad ? f.fault_colour : QColor(200, 206, 214));
    f.p.drawRect(QRectF(carriage - QPointF(10, 4), QSizeF(20, 8)));
    if (bad) {
      f.p.setBrush(Qt::NoBrush);
      f.p.setPen(QPen(f.fault_colour, 2.5));
      f.p.drawEllipse(carriage, kRingRadius, kRingRadius);
    }
  }

  // Nacelle.
  f.p.setPen(QPen(QColor(90, 200, 255), 5, Qt::SolidLine, Qt::RoundCap));
  f.p.drawLine(toScreen(b12.x(), b12.y()), toScreen(b34.x(), b34.y()));
  f.p.setBrush(QColor(255, 255, 255));
  f.p.setPen(Qt::NoPen);
  f.p.drawEllipse(toScreen(s.x[0], s.x[1]), 3.5, 3.5);
}

void ArchiView::drawForceGauges(Frame& f) {
  const telemetry::ArchiRecord& s = sample_;
  // Force gauges above the rails: the track's centre, above the carriage, is 0 N; its ends
  // are ± the drive's limit; the figure stands left of it. Each takes the first free f.row.
  const double figure_width = f.metrics.horizontalAdvance(QStringLiteral("F4 \u2212750 N")) + 6;
  const double gauge_width = figure_width + 2 * kHalfTrack;
  const double upper_rail = railY(f, 2);
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double limit = model_.drives[k].max_force;
    const double share = limit > 0.0 ? std::abs(s.applied[i]) / limit : 0.0;
    const double left = std::clamp(carriages_[k].x() - kHalfTrack - figure_width, 2.0,
                                   std::max(2.0, width() - 2.0 - gauge_width));
    const QRectF box =
        place(QRectF(left, upper_rail - kRingRadius - 3 - f.row, gauge_width, f.row), -f.row);
    const QRectF track(box.left() + figure_width, box.center().y() - 4, 2 * kHalfTrack, 8);
    const double length = std::min(share, 1.0) * kHalfTrack;
    const double zero = track.center().x();
    const QRectF bar = s.applied[i] >= 0
                           ? QRectF(zero, track.top(), length, track.height())
                           : QRectF(zero - length, track.top(), length, track.height());
    gauges_[k] = {track, bar};
    f.p.setPen(QPen(QColor(96, 102, 112), 1));
    f.p.setBrush(QColor(44, 48, 54));
    f.p.drawRect(track);
    f.p.setPen(Qt::NoPen);
    f.p.setBrush(forceColour(share));
    f.p.drawRect(bar);
    f.p.setPen(QPen(QColor(150, 156, 166), 1));
    f.p.drawLine(QPointF(zero, track.top() - 3), QPointF(zero, track.bottom() + 3));
    f.p.setPen(faulted(i) ? f.fault_colour : f.text_colour);
    f.p.drawText(QRectF(box.left(), box.top(), figure_width - 4, box.height()),
                 Qt::AlignRight | Qt::AlignVCenter, forceText(i, s.applied[i]));
  }
}

void ArchiView::drawDriveNumbers(Frame& f) {
  const telemetry::ArchiRecord& s = sample_;
  const auto [b12, b34] = jointPoints(s.x, model_.nacelle_half_width);
  const QPointF joint[4] = {b12, b12, b34, b34};
  // Drive numbers under their own rail, on the side of the carriage away from its arm; the
  // next f.line down if another is there.
  QFont bold = font();
  bold.setBold(true);
  const QFontMetricsF bold_metrics(bold);
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const bool bad = faulted(i);
    const QString text = bad ? QString("%1 FAULT").arg(i + 1) : QString::number(i + 1);
    const double w = (bad ? bold_metrics : f.metrics).horizontalAdvance(text) + 4;
    const bool arm_to_right = joint[i].x() >= s.q[i];
    const double x = arm_to_right ? carriages_[k].x() - 4 - w : carriages_[k].x() + 4;
    const QRectF r = place(QRectF(x, railY(f, i) + 5, w, f.line), f.line);
    f.p.setFont(bad ? bold : font());
    f.p.setPen(bad ? f.fault_colour : f.text_colour);
    f.p.drawText(r, Qt::AlignCenter, text);
  }
  f.p.setFont(font());
}

void ArchiView::drawGoalLabel(Frame& f, QPointF goal_centre) {
  const QString text = QStringLiteral("goal");
  const QRectF r = place(
      QRectF(goal_centre + QPointF(10, 4), QSizeF(f.metrics.horizontalAdvance(text) + 4, f.line)),
      f.line);
  f.p.setPen(goalColour());
  f.p.drawText(r, Qt::AlignCenter, text);
}

void ArchiView::drawPoseLine(Frame& f) {
  const telemetry::ArchiRecord& s = sample_;
  f.p.setPen(f.text_colour);
  f.p.drawText(QRectF(10, height() - f.line - 6, width() - 20, f.line),
               Qt::AlignLeft | Qt::AlignVCenter,
               QString("x %1 m   y %2 m   θ %3°")
                   .arg(s.x[0], 0, 'f', 4)
                   .arg(s.x[1], 0, 'f', 4)
                   .arg(units::degrees(s.x[2]), 0, 'f', 2));
}

}  // namespace nacelle::ui
