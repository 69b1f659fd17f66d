// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The console's Identify panel: design and preview the excitation (its path over one period,
// its condition number and how long it moves), run it and the validation run (the machine
// checks each before it moves; the window's Abort and E-STOP stop them like any motion), then
// the table of parameters (nominal, identified, %σ, base or not), the validation run's measured
// and predicted forces, and Save as a robot config, which offers to restart nacelle-rt on it.
// GUI thread.

#include <QPointF>
#include <QWidget>
#include <vector>

#include "link/link_layout.hpp"
#include "panels/robot_terms.hpp"

class QComboBox;
class QCustomPlot;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace nacelle::ui {

class IdentificationRunner;
class MessageLine;
class RtConnection;
class TelemetryModel;

class IdentifyPanel : public QWidget {
  Q_OBJECT

 public:
  IdentifyPanel(RtConnection& rt, TelemetryModel& telemetry, const RobotTerms& robot,
                QWidget* parent = nullptr);

  IdentificationRunner& runner() { return *runner_; }
  QTableWidget* table() const { return table_; }
  QCustomPlot* figure() const { return figure_; }
  QString message() const;
  /// Writes the identified config (and FILE.report.json); false with the reason shown.
  bool saveTo(const QString& file);

 signals:
  /// The designed excitation's path over a period (x, y in m), for the robot's drawing.
  void pathChanged(const std::vector<QPointF>& points, int current);

 private:
  void refresh();
  void showDesign();
  void showResult();
  void clearResult();
  void showChannel(int channel);
  void askSave();

  RtConnection& rt_;
  IdentificationRunner* runner_;
  RobotTerms robot_;
  QSpinBox *seed_, *periods_, *validation_periods_;
  QPushButton *design_, *run_, *abort_, *save_;
  MessageLine* message_;
  QTableWidget* table_;
  QComboBox* channel_;
  QCustomPlot* figure_;
};

}  // namespace nacelle::ui
