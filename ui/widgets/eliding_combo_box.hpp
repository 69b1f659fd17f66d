// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A combo box whose current text, when wider than the box, ends in "…" instead of being cut
// mid-word ("archi-paper: (0.95, −("), with the whole text in its tooltip beside the box's own
// tip; the pop-up's list shows every item whole. GUI thread.

#include <QComboBox>
#include <QString>

namespace nacelle::ui {

class ElidingComboBox : public QComboBox {
  Q_OBJECT

 public:
  explicit ElidingComboBox(QWidget* parent = nullptr);
  /// What the box is for; the tooltip is this, under the current item's whole text.
  void setPurpose(const QString& purpose);
  /// The current text as drawn in the box (elided to its width).
  QString shownText() const;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  void updateToolTip();
  QString purpose_;
};

}  // namespace nacelle::ui
