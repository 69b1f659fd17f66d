#pragma once
// ARCHI drawn from the telemetry: rails with each drive's stroke, carriages, arms, the nacelle,
// the target pose as a ghost, the recent path of C, the reachable band of the workspace, and a
// force bar per drive coloured by its share of the force limit. GUI thread only.

#include <QPointF>
#include <QWidget>
#include <deque>

#include "link/link_layout.hpp"
#include "robots/archi/archi_model.hpp"

namespace nacelle::ui {

class MechanismView : public QWidget {
  Q_OBJECT

 public:
  explicit MechanismView(const archi::ArchiModel& model, QWidget* parent = nullptr);

  /// The latest sample; the view repaints on the next frame.
  void show(const link::TelemetrySample& sample);
  void setConnected(bool connected);

  QSize minimumSizeHint() const override { return {480, 300}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QPointF toScreen(double x, double y) const;

  archi::ArchiModel model_;
  link::TelemetrySample sample_{};
  bool have_sample_ = false, connected_ = false;
  std::deque<QPointF> trace_;  // recent C positions (m)
  double scale_ = 1.0;
  QPointF origin_;
};

}  // namespace nacelle::ui
