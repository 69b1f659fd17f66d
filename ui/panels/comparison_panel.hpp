#pragma once
// Live strategy comparison: every strategy's drive forces overlaid (the applied one drawn
// thicker), a live table of peak and RMS force per strategy over the plot window against min-2
// and the 750 N limit, beside the paper's row; and "Compare on this move", which has nacelle-rt
// run the move once per strategy and fills the table with what it measured. GUI thread.

#include <QWidget>
#include <deque>

#include "link/link_layout.hpp"

class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace nacelle::ui {

class LivePlot;
class RtConnection;

class ComparisonPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ComparisonPanel(RtConnection& rt, QWidget* parent = nullptr);

  /// Called by the window with every telemetry sample, in order.
  void addSample(const link::TelemetrySample& sample);
  /// Ends a batch of samples: trims, refreshes the plot and the live table.
  void endBatch();

  /// Starts a comparison on nacelle-rt: preset 0 (archi-paper) or 1 (its return).
  bool compare(int preset);
  bool comparing() const { return comparing_; }
  QTableWidget* liveTable() const { return live_; }
  QTableWidget* measuredTable() const { return measured_; }
  bool exportCsv(const QString& file) const;
  /// Applies strategy k with the blend (the switch shows in the overlay).
  bool apply(int strategy);
  /// The live table over the current move (true) or over the plot window (false).
  void setOverCurrentMove(bool over_move);

 private:
  void onStatus();
  void fillMeasured(const link::Status& status);

  RtConnection& rt_;
  LivePlot* overlay_;
  LivePlot* null_overlay_;
  QTableWidget *live_, *measured_;
  QComboBox* preset_;
  QComboBox* span_;
  QPushButton *compare_, *export_;
  QProgressBar* progress_;
  QLabel* message_;
  struct Peaks {
    double time;
    double abs[3][4];  // |F| per strategy and drive
    double sum_squares[3];
  };
  std::deque<Peaks> window_;  // per-sample figures of the last plot window
  bool comparing_ = false;
  std::uint64_t comparison_id_ = 0;
  std::uint32_t applied_ = 1;
  bool over_move_ = false;
  std::uint32_t previous_state_ = 0;
};

}  // namespace nacelle::ui
