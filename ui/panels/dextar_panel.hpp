// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// DexTAR's own controls: the singularity crossing preset, the multi-model blend (ε, α) and the
// overconstraint η of eq. 12 (0 in use; non-zero for experiments), with the RT's answers.

#include <QWidget>
#include <cstdint>
#include <initializer_list>

#include "panels/value_field.hpp"

class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace nacelle::ui {

class RtConnection;
class ValueField;

class DextarPanel : public QWidget {
  Q_OBJECT

 public:
  explicit DextarPanel(RtConnection& rt, QWidget* parent = nullptr);

  /// Send the crossing preset, the blend (ε, α), the overconstraint η: nothing waits, the
  /// reply (accepted, or refused and why) shows in message() when it comes.
  void runCrossing();
  void applyBlend();
  void applyOverconstraint();
  QString message() const;
  QDoubleSpinBox* epsilonBox() const { return epsilon_; }
  QDoubleSpinBox* alphaBox() const { return alpha_; }
  QDoubleSpinBox* etaBox(int i) const { return eta_[i]; }
  /// Edited by the operator and not applied yet: not overwritten by the RT's value.
  bool edited(const QDoubleSpinBox* box) const;

 private:
  bool report(const char* what, bool accepted, const char* text);
  /// Shows the RT's value in `box` unless the operator has edited it.
  void follow(QDoubleSpinBox* box, double value);
  void markEdited(QDoubleSpinBox* box, bool edited);

  /// True (and the reason shown) if a field holds a value outside its range: nothing is sent.
  bool refuseOutOfRange(const char* what, std::initializer_list<ValueField*> fields);

  RtConnection& rt_;
  ValueField *epsilon_, *alpha_, *eta_[2];
  QPushButton* crossing_;
  QLabel* state_;
  class MessageLine* message_;
  bool following_ = false;         ///< the panel itself is setting a value, not the operator
  std::uint64_t crossing_id_ = 0;  ///< the crossing under way, 0 none
};

}  // namespace nacelle::ui
