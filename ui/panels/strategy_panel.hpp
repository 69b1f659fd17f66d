// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Force distribution applied live: two-arm like, min-2 or min-inf, the blend time of a switch,
// and the two-arm compression preload. GUI thread.

#include <QWidget>

class QButtonGroup;
class QDoubleSpinBox;
class QLabel;

namespace nacelle::ui {

class RtConnection;
class ValueField;

class StrategyPanel : public QWidget {
  Q_OBJECT

 public:
  explicit StrategyPanel(RtConnection& rt, QWidget* parent = nullptr);
  /// Selects strategy 0 two-arm, 1 min-2, 2 min-inf; a refusal shows in message() when its
  /// reply comes.
  void select(int strategy);
  QDoubleSpinBox* preloadBox() const;
  QString message() const;
  /// "minimum 2-norm, preload 0.0 N": what nacelle-rt runs.
  QString inUse() const;

 private:
  RtConnection& rt_;
  QButtonGroup* group_;
  ValueField *blend_, *preload_;
  class MessageLine* message_;
  QLabel* in_use_;
};

}  // namespace nacelle::ui
