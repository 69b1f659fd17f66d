// SPDX-License-Identifier: GPL-3.0-or-later
#include "plots/telemetry_plots.hpp"

#include <QStringList>
#include <iterator>
#include <limits>

#include "model/telemetry_model.hpp"
#include "plots/live_plot.hpp"

namespace nacelle::ui {

TelemetryPlots::TelemetryPlots(const TelemetryModel& model, QObject* parent)
    : QObject(parent), model_(model) {
  connect(&model_, &TelemetryModel::frameReady, this, &TelemetryPlots::onFrame);
  connect(&model_, &TelemetryModel::cleared, this, &TelemetryPlots::clear);
}

namespace {
constexpr double kNoLine = std::numeric_limits<double>::quiet_NaN();  // a plot's gap
}  // namespace

void TelemetryPlots::add(LivePlot* plot, std::vector<Trace> traces, Note note) {
  feeds_.push_back({plot, std::move(traces), note, {}, {}});
  plots_.push_back(plot);
  resolved_generation_ = ~std::uint64_t{0};
}

void TelemetryPlots::resolve() {
  resolved_generation_ = model_.channelsGeneration();
  for (Feed& f : feeds_) {
    f.index.clear();
    QStringList missing;
    for (const Trace& t : f.traces) {
      f.index.push_back(model_.channelIndex(t.channel));
      if (f.index.back() < 0) missing << t.channel;
    }
    // Not drawn, and said: an older nacelle-rt, or another robot's, has other channels.
    f.missing = missing.isEmpty() || model_.channels().empty()
                    ? QString()
                    : QString("nacelle-rt publishes no channel %1").arg(missing.join(", "));
  }
}

void TelemetryPlots::clear() {
  for (LivePlot* p : plots_) p->clear();
}

void TelemetryPlots::onFrame() {
  if (resolved_generation_ != model_.channelsGeneration()) resolve();
  const std::vector<link::TelemetrySample>& batch = model_.batch();
  double values[16];  // the widest plot's lines
  for (std::size_t n = 0; n < batch.size(); ++n) {
    const link::TelemetrySample& s = batch[n];
    if (model_.gapBefore(n))
      for (LivePlot* p : plots_) p->appendGap(s.time);
    for (const Feed& f : feeds_) {
      for (std::size_t k = 0; k < f.traces.size() && k < std::size(values); ++k)
        values[k] = f.index[k] >= 0 ? f.traces[k].scale * s.channels[f.index[k]] : kNoLine;
      f.plot->append(s.time, values);
    }
  }
  const bool resting = model_.resting();
  for (const Feed& f : feeds_) {
    if (!f.missing.isEmpty())
      f.plot->setNote(f.missing);
    else if (f.note != nullptr)
      f.plot->setNote(f.note(model_, model_.last()));
    f.plot->setResting(resting);
    f.plot->endBatch();
  }
}

}  // namespace nacelle::ui
