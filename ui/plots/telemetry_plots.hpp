// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The console's stack of live plots, drawn from the telemetry model: each plot's lines are
// channels of the machine's table, bound by name (resolved again whenever another nacelle-rt
// declares other channels; a name it has not is said in the plot's note). On each frame every new
// sample goes to every plot (a hole breaks every line), then each plot draws once, at its rest rate
// a second after the robot last moved. When the model forgets, the plots do. GUI thread.

#include <QObject>
#include <QString>
#include <cstdint>
#include <vector>

#include "link/link_layout.hpp"

namespace nacelle::ui {

class LivePlot;
class TelemetryModel;

class TelemetryPlots : public QObject {
 public:
  /// One line of a plot: the channel of that name, times `scale` (m to mm: 1e3).
  struct Trace {
    const char* channel;
    double scale = 1.0;
  };
  /// The plot's note for the newest sample (empty: none); `model` finds its channels.
  using Note = QString (*)(const TelemetryModel& model, const link::TelemetrySample& sample);

  TelemetryPlots(const TelemetryModel& model, QObject* parent);

  /// Adds `plot` under the others, its lines `traces` in the plot's line order (and its note
  /// by `note`).
  void add(LivePlot* plot, std::vector<Trace> traces, Note note = nullptr);
  const std::vector<LivePlot*>& plots() const { return plots_; }
  void clear();

 private:
  void onFrame();
  void resolve();

  const TelemetryModel& model_;
  struct Feed {
    LivePlot* plot;
    std::vector<Trace> traces;
    Note note;
    std::vector<int> index;  ///< of each trace's channel in the model's table, -1 none
    QString missing;         ///< the note for the names the table has not
  };
  std::vector<Feed> feeds_;
  std::uint64_t resolved_generation_ = ~std::uint64_t{0};
  std::vector<LivePlot*> plots_;
};

}  // namespace nacelle::ui
