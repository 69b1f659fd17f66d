#include "view/mechanism_view.hpp"

#include <QPainter>
#include <QPainterPath>
#include <cmath>

namespace nacelle::ui {
namespace {

constexpr int kTraceLength = 600;  // samples kept for the path (~10 s at the 60 Hz view rate)
// Drives 1, 2 ride one rail, 3, 4 another just above it (the planar model puts them on one
// line; drawn apart so both pairs stay readable).
constexpr double kRailOffset[4] = {0.0, 0.0, 0.035, 0.035};

/// Green at rest, yellow at half the force limit, red at the limit.
QColor forceColour(double share) {
  const int s = static_cast<int>(255.0 * std::clamp(share, 0.0, 1.0));
  return s < 128 ? QColor(80 + s * 150 / 128, 200, 80)
                 : QColor(230, 200 - (s - 128) * 160 / 127, 60);
}

}  // namespace

MechanismView::MechanismView(const archi::ArchiModel& model, QWidget* parent)
    : QWidget(parent), model_(model) {
  setAutoFillBackground(false);
  setToolTip(
      "ARCHI seen from above: rails and strokes, carriages, arms and nacelle (solid), "
      "target pose (dashed), recent path, and drive forces against the 750 N limit");
}

void MechanismView::show(const link::TelemetrySample& sample) {
  sample_ = sample;
  have_sample_ = true;
  trace_.emplace_back(sample.x[0], sample.x[1]);
  while (trace_.size() > kTraceLength) trace_.pop_front();
  update();
}

void MechanismView::setConnected(bool connected) {
  connected_ = connected;
  update();
}

QPointF MechanismView::toScreen(double x, double y) const {
  return {origin_.x() + scale_ * x, origin_.y() - scale_ * y};
}

void MechanismView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(24, 26, 30));

  // World window: the strokes in x, from above the rails to the arms' reach in y.
  double x_min = 1e9, x_max = -1e9;
  for (const auto& d : model_.drives) {
    x_min = std::min(x_min, d.stroke_min);
    x_max = std::max(x_max, d.stroke_max);
  }
  x_min -= 0.1;
  x_max += 0.1;
  const double y_top = 0.15, y_bottom = -model_.arm_length - 0.05;
  scale_ = std::min(width() / (x_max - x_min), height() / (y_top - y_bottom));
  origin_ = QPointF((width() - scale_ * (x_max - x_min)) / 2 - scale_ * x_min,
                    (height() - scale_ * (y_top - y_bottom)) / 2 + scale_ * y_top);

  // Reachable band: between the singularity margins of the arms.
  const double y_flat = -model_.arm_length * std::sin(model_.min_arm_angle);
  const double y_vertical = -model_.arm_length * std::sin(model_.max_arm_angle);
  p.fillRect(QRectF(toScreen(x_min, y_flat), toScreen(x_max, y_vertical)), QColor(40, 48, 58));
  p.setPen(QColor(120, 130, 140));
  p.drawText(toScreen(x_min + 0.02, y_vertical) + QPointF(4, 14), "arm margins: workspace band");

  // Rails and strokes.
  for (int i = 0; i < 4; ++i) {
    const auto& d = model_.drives[static_cast<std::size_t>(i)];
    p.setPen(QPen(QColor(90, 96, 104), 5, Qt::SolidLine, Qt::FlatCap));
    p.drawLine(toScreen(d.stroke_min, kRailOffset[i]), toScreen(d.stroke_max, kRailOffset[i]));
  }

  if (!have_sample_) {
    p.setPen(QColor(200, 200, 200));
    p.drawText(rect(), Qt::AlignCenter, connected_ ? "waiting for telemetry" : "no nacelle-rt");
    return;
  }
  const link::TelemetrySample& s = sample_;
  const double d = model_.nacelle_half_width;
  const auto joints = [&](const double* pose) {
    const double c = std::cos(pose[2]), sn = std::sin(pose[2]);
    return std::pair{QPointF(pose[0] - d * c, pose[1] - d * sn),
                     QPointF(pose[0] + d * c, pose[1] + d * sn)};
  };

  // Path of C.
  if (trace_.size() > 1) {
    QPainterPath path(toScreen(trace_.front().x(), trace_.front().y()));
    for (const QPointF& c : trace_) path.lineTo(toScreen(c.x(), c.y()));
    p.setPen(QPen(QColor(90, 160, 220, 160), 1.5));
    p.drawPath(path);
  }

  // Target (ghost).
  const auto [g12, g34] = joints(s.x_desired);
  p.setPen(QPen(QColor(220, 220, 120), 2, Qt::DashLine));
  p.drawLine(toScreen(g12.x(), g12.y()), toScreen(g34.x(), g34.y()));

  // Arms, carriages, force bars.
  const auto [b12, b34] = joints(s.x);
  const QPointF joint[4] = {b12, b12, b34, b34};
  for (int i = 0; i < 4; ++i) {
    const QPointF carriage = toScreen(s.q[i], kRailOffset[i]);
    p.setPen(QPen(QColor(170, 176, 186), 2));
    p.drawLine(carriage, toScreen(joint[i].x(), joint[i].y()));
    const double share =
        std::abs(s.applied[i]) / model_.drives[static_cast<std::size_t>(i)].max_force;
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(200, 206, 214));
    p.drawRect(QRectF(carriage - QPointF(10, 6), QSizeF(20, 12)));
    // Force bar above the carriage: length and colour by the share of the limit, signed.
    const double length = std::clamp(share, 0.0, 1.0) * 60.0 * (s.applied[i] >= 0 ? 1 : -1);
    p.setBrush(forceColour(share));
    p.drawRect(QRectF(carriage + QPointF(std::min(0.0, length), -16 - 8 * (i % 2)),
                      QSizeF(std::abs(length), 5)));
    p.setPen(QColor(200, 204, 210));
    p.drawText(carriage + QPointF(-8, 24 + 12 * (i % 2)), QString::number(i + 1));
  }

  // Nacelle.
  p.setPen(QPen(QColor(90, 200, 255), 5, Qt::SolidLine, Qt::RoundCap));
  p.drawLine(toScreen(b12.x(), b12.y()), toScreen(b34.x(), b34.y()));
  p.setBrush(QColor(255, 255, 255));
  p.setPen(Qt::NoPen);
  p.drawEllipse(toScreen(s.x[0], s.x[1]), 3.5, 3.5);

  p.setPen(QColor(200, 204, 210));
  p.drawText(QPointF(10, height() - 10), QString("x %1 m   y %2 m   θ %3°")
                                             .arg(s.x[0], 0, 'f', 4)
                                             .arg(s.x[1], 0, 'f', 4)
                                             .arg(s.x[2] * 180.0 / M_PI, 0, 'f', 2));
  if (!connected_) {
    p.setPen(QColor(255, 90, 80));
    p.drawText(rect().adjusted(0, 10, 0, 0), Qt::AlignHCenter | Qt::AlignTop,
               "nacelle-rt LOST: last known pose");
  }
}

}  // namespace nacelle::ui
