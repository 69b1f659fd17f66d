// SPDX-License-Identifier: GPL-3.0-or-later
#include "view/five_bar_view.hpp"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

namespace nacelle::ui {
namespace {

constexpr int kPathSamples = 600;
constexpr double kXMin = -0.16, kXMax = 0.16, kYMin = -0.04, kYMax = 0.19;

QColor torqueColour(double share) {
  const int s = static_cast<int>(255.0 * std::clamp(share, 0.0, 1.0));
  return s < 128 ? QColor(80 + s * 150 / 128, 200, 80)
                 : QColor(230, 200 - (s - 128) * 160 / 127, 60);
}

}  // namespace

FiveBarView::FiveBarView(const five_bar::FiveBarModel& model, double torque_limit, QWidget* parent)
    : QWidget(parent), kinematics_(model), torque_limit_(torque_limit) {
  setFocusPolicy(Qt::ClickFocus);  // a click here takes the keyboard from a text field
  setToolTip(
      "DexTAR seen from above: motors A and E, links and end effector C (solid), target "
      "(dashed), recent path, the Type 2 singularity (red) with the singular zone around it, "
      "and motor torques against the limit");
  computeLocus();
}

void FiveBarView::computeLocus() {
  // δ changes sign across the Type 2 curve: scan columns of reachable points for it.
  locus_.clear();
  for (int i = 0; i <= 160; ++i) {
    const double x = kXMin + (kXMax - kXMin) * i / 160.0;
    double previous = 0.0;
    bool have_previous = false;
    for (int j = 0; j <= 400; ++j) {
      const five_bar::Point c(x, kYMin + (kYMax - kYMin) * j / 400.0);
      five_bar::Joints q;
      if (!kinematics_.inverse(c, q)) {
        have_previous = false;
        continue;
      }
      const double d = kinematics_.delta(c, q);
      if (have_previous && (d > 0) != (previous > 0)) locus_.push_back(c);
      previous = d;
      have_previous = true;
    }
  }
}

void FiveBarView::setZone(double delta) {
  if (delta == zone_) return;
  zone_ = delta;
  zone_points_.clear();
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 120; ++j) {
      const five_bar::Point c(kXMin + (kXMax - kXMin) * i / 80.0,
                              kYMin + (kYMax - kYMin) * j / 120.0);
      five_bar::Joints q;
      if (kinematics_.inverse(c, q) && std::abs(kinematics_.delta(c, q)) < zone_)
        zone_points_.push_back(c);
    }
  update();
}

void FiveBarView::show(const telemetry::DextarRecord& sample) {
  sample_ = sample;
  have_sample_ = true;
  trace_.emplace_back(sample.x[0], sample.x[1]);
  while (trace_.size() > kPathSamples) trace_.pop_front();
  update();
}

void FiveBarView::setConnected(bool connected) {
  connected_ = connected;
  update();
}

QPointF FiveBarView::toScreen(const five_bar::Point& p) const {
  return {origin_.x() + scale_ * p.x(), origin_.y() - scale_ * p.y()};
}

void FiveBarView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(24, 26, 30));
  scale_ = std::min(width() / (kXMax - kXMin), (height() - 70) / (kYMax - kYMin));
  origin_ =
      QPointF(width() / 2.0, (height() - 30 - scale_ * (kYMax - kYMin)) / 2 + 20 + scale_ * kYMax);

  // Singular zone, then the locus.
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(120, 50, 50, 70));
  const double cell = 0.7 * scale_ * (kXMax - kXMin) / 80.0;
  for (const five_bar::Point& c : zone_points_) p.drawEllipse(toScreen(c), cell, cell);
  p.setBrush(QColor(239, 83, 80));
  for (const five_bar::Point& c : locus_) p.drawEllipse(toScreen(c), 1.3, 1.3);
  p.setPen(QColor(239, 120, 110));
  p.drawText(QPointF(10, 18), "red: Type 2 singularity");
  p.drawText(QPointF(10, 34), "shaded: singular zone (crossing only)");

  const five_bar::Point motors[2] = {kinematics_.motorA(), kinematics_.motorE()};
  p.setBrush(QColor(200, 206, 214));
  p.setPen(Qt::NoPen);
  for (const auto& m : motors) p.drawEllipse(toScreen(m), 7, 7);

  if (!have_sample_) {
    p.setPen(QColor(200, 200, 200));
    p.drawText(rect(), Qt::AlignCenter, connected_ ? "waiting for telemetry" : "no nacelle-rt");
    return;
  }
  const telemetry::DextarRecord& s = sample_;
  if (trace_.size() > 1) {
    QPainterPath path(toScreen(trace_.front()));
    for (const five_bar::Point& c : trace_) path.lineTo(toScreen(c));
    p.setPen(QPen(QColor(90, 160, 220, 160), 1.5));
    p.setBrush(Qt::NoBrush);
    p.drawPath(path);
  }
  // Target.
  p.setPen(QPen(QColor(220, 220, 120), 1.5, Qt::DashLine));
  p.setBrush(Qt::NoBrush);
  p.drawEllipse(toScreen(five_bar::Point(s.x_desired[0], s.x_desired[1])), 6, 6);

  // Links from the measured angles and the estimated C.
  const five_bar::Joints q(s.q[0], s.q[1]);
  const five_bar::Elbows e = kinematics_.elbows(q);
  const five_bar::Point c(s.x[0], s.x[1]);
  p.setPen(QPen(QColor(170, 176, 186), 4, Qt::SolidLine, Qt::RoundCap));
  p.drawLine(toScreen(motors[0]), toScreen(e.b));
  p.drawLine(toScreen(motors[1]), toScreen(e.d));
  const QColor distal = s.assembly_mode >= 0 ? QColor(90, 200, 255) : QColor(255, 170, 60);
  p.setPen(QPen(distal, 4, Qt::SolidLine, Qt::RoundCap));
  p.drawLine(toScreen(e.b), toScreen(c));
  p.drawLine(toScreen(e.d), toScreen(c));
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(255, 255, 255));
  p.drawEllipse(toScreen(c), 4, 4);

  // The simulation's true platform when it is not where the controller estimates it (a
  // compliant loop, or the wrong assembly mode): its distal links dashed, a red ring at C.
  const five_bar::Point truth(s.x_true[0], s.x_true[1]);
  const double apart_mm = 1e3 * (truth - c).norm();
  const bool show_truth = s.knowsTruth() && apart_mm > kTruthShownFromMm;
  if (show_truth) {
    p.setPen(QPen(truthColour(), 1.5, Qt::DashLine));
    p.setBrush(Qt::NoBrush);
    p.drawLine(toScreen(e.b), toScreen(truth));
    p.drawLine(toScreen(e.d), toScreen(truth));
    p.setPen(QPen(truthColour(), 2));
    p.drawEllipse(toScreen(truth), 7, 7);
  }

  // Torque bars under the motors.
  for (int i = 0; i < 2; ++i) {
    const double share = std::abs(s.applied[i]) / torque_limit_;
    const double length = std::clamp(share, 0.0, 1.0) * 70.0 * (s.applied[i] >= 0 ? 1 : -1);
    const QPointF at = toScreen(motors[i]) + QPointF(0, 18);
    p.setBrush(torqueColour(share));
    p.drawRect(QRectF(at + QPointF(std::min(0.0, length), 0), QSizeF(std::abs(length), 6)));
    p.setPen(QColor(200, 204, 210));
    p.drawText(at + QPointF(-30, 22),
               QString("τ%1 %2 N·m").arg(i + 1).arg(s.applied[i], 0, 'f', 2));
    p.setPen(Qt::NoPen);
  }

  p.setPen(QColor(200, 204, 210));
  p.drawText(QPointF(10, height() - 26), QString("x %1 m   y %2 m   δ %3   σ %4")
                                             .arg(s.x[0], 0, 'f', 4)
                                             .arg(s.x[1], 0, 'f', 4)
                                             .arg(s.delta, 0, 'f', 3)
                                             .arg(s.sigma, 0, 'f', 2));
  p.drawText(QPointF(10, height() - 10),
             QString("assembly mode %1   η (%2, %3) N·m")
                 .arg(s.assembly_mode >= 0 ? "+1 (blue)" : "−1 (orange)")
                 .arg(s.eta[0], 0, 'f', 1)
                 .arg(s.eta[1], 0, 'f', 1));
  if (show_truth) {
    p.setPen(QColor(255, 120, 110));
    p.drawText(QPointF(10, height() - 42),
               QString("red ring: the simulated platform, %1 mm from the estimate")
                   .arg(apart_mm, 0, 'f', apart_mm < 10.0 ? 2 : 0));
  }
  if (!connected_) {
    p.setPen(QColor(255, 90, 80));
    p.drawText(rect().adjusted(0, 30, 0, 0), Qt::AlignHCenter | Qt::AlignTop,
               "nacelle-rt LOST: last known position");
  }
}

}  // namespace nacelle::ui
