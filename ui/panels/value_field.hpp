// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A number the operator types. A spin box clamps an out-of-range entry to its limit behind the
// operator's back (type 400 N, get 300 N); this one keeps what was typed, shows it in red with
// the allowed range, and the panel refuses to use it with a message that says why. GUI thread.

#include <QDoubleSpinBox>
#include <QString>

namespace nacelle::ui {

class ValueField : public QDoubleSpinBox {
  Q_OBJECT

 public:
  /// `name` and `unit` make the messages ("preload 400 N is outside −300 … 300 N").
  ValueField(const QString& name, const QString& unit, double min, double max, int decimals,
             QWidget* parent = nullptr);

  bool acceptable() const;
  /// Why the value cannot be used, empty when it can.
  QString problem() const;
  double allowedMin() const { return min_; }
  double allowedMax() const { return max_; }
  /// Edited and not yet applied (amber): a panel that follows the RT's value leaves it alone.
  void setEdited(bool edited);
  bool edited() const;

 private:
  void showAcceptable();
  void setFlag(const char* flag, bool on);

  QString name_, unit_;
  double min_, max_;
};

}  // namespace nacelle::ui
