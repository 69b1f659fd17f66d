// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR drawn from the telemetry: the motors and the four links in their current assembly
// mode, the target as a ghost, the recent path, the Type 2 singularity locus with the singular
// zone (|δ| < αε) around it, and a torque bar per motor coloured by its share of the limit.
// GUI thread only.

#include <QPointF>
#include <QWidget>
#include <deque>
#include <vector>

#include "robots/five_bar/five_bar_kinematics.hpp"
#include "telemetry/dextar_channels.hpp"

namespace nacelle::ui {

class FiveBarView : public QWidget {
  Q_OBJECT

 public:
  /// The true platform is drawn once it is this far from the estimate (mm).
  static constexpr double kTruthShownFromMm = 0.2;
  static QColor truthColour() { return {255, 90, 80}; }

  FiveBarView(const five_bar::FiveBarModel& model, double torque_limit, QWidget* parent = nullptr);

  /// The latest sample's record: drawn at the next paint.
  void show(const telemetry::DextarRecord& record);
  void setConnected(bool connected);
  /// Forgets the path (a new nacelle-rt: its clock starts again at 0).
  void clearTrace() {
    trace_.clear();
    update();
  }
  /// The zone drawn around the singular locus: |δ| below this (αε of the RT's blend).
  void setZone(double delta);

  QSize minimumSizeHint() const override { return {420, 300}; }
  /// Where a point of the plane is drawn (after the last paint).
  QPointF pointOnScreen(const five_bar::Point& p) const { return toScreen(p); }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QPointF toScreen(const five_bar::Point& p) const;
  void computeLocus();

  five_bar::FiveBarKinematics kinematics_;
  double torque_limit_;
  double zone_ = 0.0;
  std::vector<five_bar::Point> locus_;        // δ = 0 in this working mode
  std::vector<five_bar::Point> zone_points_;  // grid points with |δ| < zone
  telemetry::DextarRecord sample_{};
  bool have_sample_ = false, connected_ = false;
  std::deque<five_bar::Point> trace_;
  double scale_ = 1.0;
  QPointF origin_;
};

}  // namespace nacelle::ui
