// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The plots' keys whenever the pointer is over a plot: P pauses and resumes them even while a
// text field has the keyboard (it would otherwise type "p" there, or filter the event log on
// it). Elsewhere the keys are the window's shortcuts as usual. GUI thread.

#include <QObject>
#include <vector>

class QAction;

namespace nacelle::ui {

class LivePlot;

class PlotKeys : public QObject {
  Q_OBJECT

 public:
  /// `pause`: the checkable action that pauses every plot (View → Pause plots).
  PlotKeys(QAction* pause, std::vector<LivePlot*> plots, QObject* parent);
  ~PlotKeys() override;

  /// True when the pointer is over one of the plots.
  bool pointerOverPlots() const;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  QAction* pause_;
  std::vector<LivePlot*> plots_;
};

}  // namespace nacelle::ui
