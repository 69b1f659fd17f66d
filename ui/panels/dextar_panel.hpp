#pragma once
// DexTAR's own controls: the singularity crossing preset, the multi-model blend (ε, α) and the
// overconstraint η of eq. 12 (0 in use; non-zero for experiments), with the RT's answers.

#include <QWidget>

class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace nacelle::ui {

class RtConnection;

class DextarPanel : public QWidget {
  Q_OBJECT

 public:
  explicit DextarPanel(RtConnection& rt, QWidget* parent = nullptr);

  /// Sends the crossing preset; false (and the reason shown) if refused.
  bool runCrossing();
  bool applyBlend();
  bool applyOverconstraint();
  QString message() const;

 private:
  bool report(const char* what, bool accepted, const char* text);

  RtConnection& rt_;
  QDoubleSpinBox *epsilon_, *alpha_, *eta_[2];
  QPushButton* crossing_;
  QLabel *state_, *message_;
};

}  // namespace nacelle::ui
