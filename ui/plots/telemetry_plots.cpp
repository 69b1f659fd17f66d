// SPDX-License-Identifier: GPL-3.0-or-later
#include "plots/telemetry_plots.hpp"

#include "model/telemetry_model.hpp"
#include "plots/live_plot.hpp"

namespace nacelle::ui {

TelemetryPlots::TelemetryPlots(const TelemetryModel& model, QObject* parent)
    : QObject(parent), model_(model) {
  connect(&model_, &TelemetryModel::frameReady, this, &TelemetryPlots::onFrame);
  connect(&model_, &TelemetryModel::cleared, this, &TelemetryPlots::clear);
}

void TelemetryPlots::add(LivePlot* plot, Channels channels, Note note) {
  feeds_.push_back({plot, channels, note});
  plots_.push_back(plot);
}

void TelemetryPlots::clear() {
  for (LivePlot* p : plots_) p->clear();
}

void TelemetryPlots::onFrame() {
  const std::vector<link::TelemetrySample>& batch = model_.batch();
  double values[16];  // the widest plot's channels
  for (std::size_t n = 0; n < batch.size(); ++n) {
    const link::TelemetrySample& s = batch[n];
    if (model_.gapBefore(n))
      for (LivePlot* p : plots_) p->appendGap(s.time);
    for (const Feed& f : feeds_) {
      f.channels(s, values);
      f.plot->append(s.time, values);
    }
  }
  const bool resting = model_.resting();
  for (const Feed& f : feeds_) {
    if (f.note != nullptr) f.plot->setNote(f.note(model_.last()));
    f.plot->setResting(resting);
    f.plot->endBatch();
  }
}

}  // namespace nacelle::ui
