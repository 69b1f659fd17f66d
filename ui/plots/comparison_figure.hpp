// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The figure of a completed comparison: one column per run (its strategy applied, drawn
// thicker), every strategy's forces above and null-space projections below, every column on
// the same scales so the runs compare at a glance, under a caption with the measured peaks.
// The same size whatever the panel's, so two exports compare.

#include <QFont>
#include <QImage>
#include <QString>

#include "link/link_layout.hpp"
#include "model/comparison_recording.hpp"
#include "telemetry/comparison_report.hpp"

namespace nacelle::ui {

inline constexpr int kComparisonFigureWidth = 1500, kComparisonFigureHeight = 800;

/// `report`: what nacelle-rt measured of the comparison (its runs); `move`: what was
/// compared, for the caption ("the paper's 400 ms move").
QImage drawComparisonFigure(const ComparisonRecording& recording,
                            const telemetry::ComparisonReport& report, const QString& move,
                            const QFont& font);

}  // namespace nacelle::ui
