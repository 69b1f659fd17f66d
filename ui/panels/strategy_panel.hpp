#pragma once
// Force distribution applied live: two-arm like, min-2 or min-inf, the blend time of a switch,
// and the two-arm compression preload. GUI thread.

#include <QWidget>

class QButtonGroup;
class QDoubleSpinBox;
class QLabel;

namespace nacelle::ui {

class RtConnection;

class StrategyPanel : public QWidget {
  Q_OBJECT

 public:
  explicit StrategyPanel(RtConnection& rt, QWidget* parent = nullptr);
  /// Selects strategy 0 two-arm, 1 min-2, 2 min-inf; false and the reason if refused.
  bool select(int strategy);

 private:
  RtConnection& rt_;
  QButtonGroup* group_;
  QDoubleSpinBox *blend_, *preload_;
  QLabel* message_;
};

}  // namespace nacelle::ui
