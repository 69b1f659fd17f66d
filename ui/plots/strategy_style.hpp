// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Each force-distribution strategy as the console shows it: its name (distribution's, the one
// of the command line and the JSON) and its colour in the live plots and tables. GUI thread.

#include <QColor>
#include <QString>

#include "distribution/force_distribution.hpp"

namespace nacelle::ui {

/// Indexed like distribution::kAllStrategies.
inline const QColor kStrategyColour[distribution::kStrategyCount] = {
    QColor(255, 167, 38), QColor(79, 195, 247), QColor(102, 187, 106)};

/// "two-arm", "min-2" or "min-inf" for the strategy at `index` of kAllStrategies.
inline QString strategyText(int index) {
  const std::string_view name =
      distribution::strategyName(static_cast<distribution::Strategy>(index));
  return QString::fromLatin1(name.data(), static_cast<qsizetype>(name.size()));
}

}  // namespace nacelle::ui
