// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Live strategy comparison: every strategy's drive forces overlaid (the applied one drawn
// thicker), a live table of peak and RMS force per strategy over the plot window against min-2
// and the drives' force limit, beside the paper's row; and "Compare on this move", which has
// nacelle-rt run the move once per strategy, fills the table with what it measured and keeps a
// figure of the three measured moves (the overlays' channels, one column per run, on common
// scales). Export saves that table and that figure, where the operator says. It draws from the
// telemetry model, which keeps the live table's window; the figure is plots/comparison_figure's.
// GUI thread.

#include <QImage>
#include <QString>
#include <QWidget>
#include <vector>

#include "link/link_layout.hpp"
#include "model/comparison_recording.hpp"
#include "model/record_binding.hpp"
#include "model/strategy_window.hpp"
#include "robots/archi/archi_model.hpp"
#include "telemetry/comparison_report.hpp"

class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace nacelle::ui {

class LivePlot;
class RtConnection;
class TelemetryModel;

class ComparisonPanel : public QWidget {
  Q_OBJECT

 public:
  /// Draws from `telemetry` (and has it keep the strategies' window for the live table); the
  /// margins are to the model's drive force limit.
  ComparisonPanel(RtConnection& rt, TelemetryModel& telemetry, const archi::ArchiModel& model,
                  QWidget* parent = nullptr);

  /// Starts a comparison on nacelle-rt: preset 0 (archi-paper) or 1 (its return). Nothing
  /// waits: a refusal shows in lastMessage() when its reply comes.
  void compare(int preset);
  bool comparing() const { return comparing_; }
  QTableWidget* liveTable() const { return live_; }
  QTableWidget* measuredTable() const { return measured_; }
  bool exportCsv(const QString& file) const;
  /// Writes the measured table to `csv_file` and the figure of the compared move beside it
  /// (same name, .png); replaces files without asking (the Export button's dialog asks).
  /// Refused before a comparison has completed. Every outcome is shown in the panel.
  bool exportTo(const QString& csv_file);
  /// The three measured moves of the last completed comparison; null before one.
  const QImage& comparedFigure() const { return figure_; }
  QPushButton* exportButton() const { return export_; }
  /// Samples the figure holds of run k (0 two-arm, 1 min-2, 2 min-inf).
  std::size_t recordedSamples(int run) const;
  /// What the figure is drawn from.
  const ComparisonRecording& recording() const { return recording_; }
  QString lastMessage() const;
  /// Applies strategy k with the blend (the switch shows in the overlay); a refusal shows in
  /// lastMessage() when its reply comes.
  void apply(int strategy);
  /// The live table over the current move (true) or over the plot window (false).
  void setOverCurrentMove(bool over_move);

 private:
  /// The overlays of every strategy's forces and null-space projections.
  void makeOverlays();
  /// Offers a file for the measured table and its figure (nothing to export until compared).
  void askExport();
  /// A frame of telemetry: the overlays, the comparison's recording and the live table.
  void onFrame();
  /// The telemetry was forgotten (a new nacelle-rt): so are the overlays, and a comparison
  /// under way is lost with its RT.
  void clearLive();
  void onStatus();
  /// A comparison under way that cannot end (its nacelle-rt is gone): Compare is free again.
  void abandonComparison(const QString& why);
  void fillMeasured(const telemetry::ComparisonReport& report);
  /// figure_ from the runs recorded.
  void takeFigure(const telemetry::ComparisonReport& report);
  /// The comparison measured and its last run's trail recorded (or no longer coming): the
  /// figure, and Compare free again.
  void finishComparison();
  /// The operator chose `csv_file` in the dialog: export, once the figure's file may be
  /// replaced too.
  void exportChosen(const QString& csv_file);

  RtConnection& rt_;
  TelemetryModel& telemetry_;
  double force_limit_;  ///< N: what the margins are to: the running nacelle-rt's drive limit (the
                        ///< model's until it says)
  LivePlot* overlay_;
  LivePlot* null_overlay_;
  QTableWidget *live_, *measured_;
  QComboBox* preset_;
  QComboBox* span_;
  QPushButton *compare_, *export_;
  QProgressBar* progress_;
  class MessageLine* message_;
  bool comparing_ = false;
  std::uint64_t comparison_id_ = 0;
  ComparisonRecording recording_;   ///< the figure's data
  StrategyWindow strategy_window_;  ///< the live table's samples
  RecordBinding<telemetry::ArchiRecord> record_;
  /// nacelle-rt said done: the table is filled, the figure waits for the last run's trail.
  bool finishing_ = false;
  /// What nacelle-rt measured, as the status that said done had it: the figure's peaks.
  telemetry::ComparisonReport done_report_{};
  double done_at_ = 0.0;  ///< telemetry time of the newest sample then (s)
  double newest_ = 0.0;   ///< telemetry time of the newest sample (s)
  /// How long after done the trail may still come (s of telemetry), beyond its own length.
  static constexpr double kTrailWait = 1.0;
  int compared_preset_ = 0;
  QImage figure_;
  QString export_folder_;  ///< where the last export went: the next one is offered there
};

}  // namespace nacelle::ui
