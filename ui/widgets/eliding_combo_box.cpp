// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/eliding_combo_box.hpp"

#include <QStyleOptionComboBox>
#include <QStylePainter>

namespace nacelle::ui {

ElidingComboBox::ElidingComboBox(QWidget* parent) : QComboBox(parent) {
  connect(this, &QComboBox::currentIndexChanged, this, &ElidingComboBox::updateToolTip);
}

void ElidingComboBox::setPurpose(const QString& purpose) {
  purpose_ = purpose;
  updateToolTip();
}

void ElidingComboBox::updateToolTip() {
  setToolTip(currentText().isEmpty() ? purpose_ : currentText() + "\n" + purpose_);
}

QString ElidingComboBox::shownText() const {
  QStyleOptionComboBox option;
  initStyleOption(&option);
  const QRect field =
      style()->subControlRect(QStyle::CC_ComboBox, &option, QStyle::SC_ComboBoxEditField, this);
  return fontMetrics().elidedText(currentText(), Qt::ElideRight, field.width() - 2);
}

void ElidingComboBox::paintEvent(QPaintEvent*) {
  // QComboBox's own paint, with the label's text elided (the style draws it clipped).
  QStylePainter painter(this);
  QStyleOptionComboBox option;
  initStyleOption(&option);
  painter.drawComplexControl(QStyle::CC_ComboBox, option);
  option.currentText = shownText();
  painter.drawControl(QStyle::CE_ComboBoxLabel, option);
}

}  // namespace nacelle::ui
