// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/value_field.hpp"

#include <algorithm>
#include <cmath>

#include <QStyle>

namespace nacelle::ui {

ValueField::ValueField(const QString& name, const QString& unit, double min, double max,
                       int decimals, QWidget* parent)
    : QDoubleSpinBox(parent), name_(name), unit_(unit), min_(min), max_(max) {
  setDecimals(decimals);
  // Room to type well past the allowed range, so nothing is clamped; the check is ours.
  const double reach = 100.0 * std::max({std::abs(min), std::abs(max), 1.0});
  setRange(-reach, reach);
  if (!unit.isEmpty()) setSuffix(" " + unit);
  setKeyboardTracking(true);
  // One sheet, two marks: red out of range wins over amber edited.
  setStyleSheet(
      "QDoubleSpinBox[edited=\"true\"] { color: #ffa726; }"
      "QDoubleSpinBox[outOfRange=\"true\"] { color: #ef5350; font-weight: bold; }");
  connect(this, &QDoubleSpinBox::valueChanged, this, [this] { showAcceptable(); });
  showAcceptable();
}

bool ValueField::acceptable() const {
  return std::isfinite(value()) && value() >= min_ && value() <= max_;
}

QString ValueField::problem() const {
  if (acceptable()) return {};
  const QString unit = unit_.isEmpty() ? QString() : " " + unit_;
  return QString("%1 %2%3 is outside %4 to %5%3: not sent")
      .arg(name_, locale().toString(value(), 'g', 6), unit, locale().toString(min_, 'g', 6),
           locale().toString(max_, 'g', 6));
}

void ValueField::showAcceptable() {
  const bool ok = acceptable();
  if (property("outOfRange").toBool() == !ok) return;
  setFlag("outOfRange", !ok);
  const QString tip = toolTip().section("\n(allowed", 0, 0);
  setToolTip(ok ? tip : tip + QString("\n(allowed %1 to %2 %3)").arg(min_).arg(max_).arg(unit_));
}

void ValueField::setEdited(bool edited) {
  setFlag("edited", edited);
}

bool ValueField::edited() const {
  return property("edited").toBool();
}

void ValueField::setFlag(const char* flag, bool on) {
  if (property(flag).toBool() == on) return;
  setProperty(flag, on);
  // A dynamic property takes effect in the sheet only after a re-polish.
  style()->unpolish(this);
  style()->polish(this);
  update();
}

}  // namespace nacelle::ui
