// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// ARCHI drawn from the telemetry: rails with each drive's stroke, carriages, arms, the nacelle,
// the target pose as a ghost, the goal of the next move as a dotted preview, the recent path of
// C, the reachable band of the workspace, a force gauge per drive (its force against the
// drive's limit, signed, with the figure), and the drive a latched fault concerns in red.
// GUI thread only.

#include <QPointF>
#include <QPolygonF>
#include <QRectF>
#include <QString>
#include <QWidget>
#include <array>
#include <cstdint>
#include <deque>
#include <vector>

#include "robots/archi/archi_model.hpp"
#include "telemetry/archi_channels.hpp"

namespace nacelle::ui {

class ArchiView : public QWidget {
  Q_OBJECT

 public:
  explicit ArchiView(const archi::ArchiModel& model, QWidget* parent = nullptr);

  /// The latest sample's record and time (s since nacelle-rt started); the view repaints on
  /// the next frame if what it draws changed.
  void show(const telemetry::ArchiRecord& record, double time);
  void setConnected(bool connected);
  /// The latched fault (Status::fault_drives, Status::fault): bit i marks drive i + 1 in red.
  /// 0 and an empty text: no fault. Cheap to call every frame with the same values.
  void setFault(std::uint32_t fault_drives, const QString& text);
  /// The goal the trajectory panel would move to, drawn dotted until the target reaches it.
  void setGoalPreview(double x, double y, double theta);
  void clearGoalPreview();
  /// Forgets the path of C: a restarted nacelle-rt starts its clock and its pose afresh.
  void clearTrace();
  /// A program's path: where C goes, start first then each move's goal (m); `current` the
  /// index of the goal being moved to (-1 none). Empty: none drawn.
  void setProgramPath(const std::vector<QPointF>& points, int current = -1);
  std::size_t programPathLength() const { return program_path_.size(); }

  QSize minimumSizeHint() const override { return {480, 300}; }

  // What the last paint drew, for tests (widget pixels).
  /// Every text placed by the last paint (force gauges, drive labels, goal): none overlaps.
  std::vector<QRectF> labelRects() const;
  /// Drive i's full-scale track (−limit at the left, 0 at the centre, +limit at the right).
  QRectF forceTrack(int drive) const { return gauges_[static_cast<std::size_t>(drive)].track; }
  /// Drive i's bar inside its track.
  QRectF forceBar(int drive) const { return gauges_[static_cast<std::size_t>(drive)].bar; }
  QPointF carriageAt(int drive) const { return carriages_[static_cast<std::size_t>(drive)]; }
  /// World (m) to widget pixels, as of the last paint.
  QPointF screenPoint(double x, double y) const { return toScreen(x, y); }
  bool goalPreviewShown() const { return goal_shown_; }
  std::size_t traceLength() const { return trace_.size(); }

  static QColor goalColour() { return {224, 96, 255}; }
  static QColor faultColour() { return {255, 64, 48}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  // One paint, part by part, in drawing order (later parts over earlier ones).
  struct Frame;
  /// The world window (the strokes in x, the arms' reach in y) into the widget: scale_, origin_.
  void layOut(const Frame& f, double& x_min, double& x_max);
  void drawWorkspaceBand(Frame& f, double x_min, double x_max);
  void drawRails(Frame& f);
  void drawStatusLine(Frame& f);
  void drawPaths(Frame& f);
  void drawTarget(Frame& f);
  /// The goal of the next move, where it differs from the target; its centre on screen.
  QPointF drawGoal(Frame& f);
  void drawArmsAndNacelle(Frame& f);
  void drawForceGauges(Frame& f);
  void drawDriveNumbers(Frame& f);
  void drawGoalLabel(Frame& f, QPointF goal_centre);
  void drawPoseLine(Frame& f);
  bool faulted(int drive) const;
  /// Screen height of drive `drive`'s rail (once origin_ is set).
  double railY(const Frame& f, int drive) const;

  QPointF toScreen(double x, double y) const;
  /// What a paint shows of a sample, rounded as drawn: equal figures paint the same picture.
  static std::array<long, 16> drawnFigures(const telemetry::ArchiRecord& s);
  /// `r` moved by `step` until it overlaps no text placed yet this frame; the result is
  /// recorded as placed.
  QRectF place(QRectF r, double step);

  archi::ArchiModel model_;
  telemetry::ArchiRecord sample_{};
  double time_ = 0.0;  ///< of sample_
  bool have_sample_ = false, connected_ = false;
  std::array<long, 16> drawn_figures_{};
  std::deque<QPointF> trace_;  // recent C positions (m)
  QPolygonF trace_screen_;     // reused every frame: no allocation once it has grown
  double scale_ = 1.0;
  QPointF origin_;

  std::vector<QPointF> program_path_;
  int program_current_ = -1;
  std::uint32_t fault_drives_ = 0;
  QString fault_text_;
  bool has_goal_ = false, goal_shown_ = false;
  double goal_[3] = {};

  struct Gauge {
    QRectF track, bar;
  };
  std::array<Gauge, 4> gauges_{};
  std::array<QPointF, 4> carriages_{};
  static constexpr std::size_t kMaxLabels = 16;
  std::array<QRectF, kMaxLabels> labels_{};
  std::size_t label_count_ = 0;
};

}  // namespace nacelle::ui
