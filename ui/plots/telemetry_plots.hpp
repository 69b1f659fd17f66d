// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The console's stack of live plots, drawn from the telemetry model: each plot with the
// function that takes its channels out of a sample. On each frame every new sample goes to
// every plot (a hole breaks every line), then each plot draws once, at its rest rate a second
// after the robot last moved. When the model forgets, the plots do. GUI thread.

#include <QObject>
#include <QString>
#include <vector>

#include "link/link_layout.hpp"

namespace nacelle::ui {

class LivePlot;
class TelemetryModel;

class TelemetryPlots : public QObject {
 public:
  /// Writes the plot's channels of `sample` to `values`, in the plot's channel order.
  using Channels = void (*)(const link::TelemetrySample& sample, double* values);
  /// The plot's note for the newest sample (empty: none).
  using Note = QString (*)(const link::TelemetrySample& sample);

  TelemetryPlots(const TelemetryModel& model, QObject* parent);

  /// Adds `plot` under the others, fed by `channels` (and its note by `note`).
  void add(LivePlot* plot, Channels channels, Note note = nullptr);
  const std::vector<LivePlot*>& plots() const { return plots_; }
  void clear();

 private:
  void onFrame();

  const TelemetryModel& model_;
  struct Feed {
    LivePlot* plot;
    Channels channels;
    Note note;
  };
  std::vector<Feed> feeds_;
  std::vector<LivePlot*> plots_;
};

}  // namespace nacelle::ui
