// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/program_editor.hpp"

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include "config/program_file.hpp"
#include "panels/program_step_table.hpp"

namespace nacelle::ui {

using program::Step;
using program::StepKind;

ProgramEditor::ProgramEditor(const ProgramTerms& terms, QWidget* panel)
    : QObject(panel), terms_(terms) {
  program_.robot = terms.robot;
  open_ = new QPushButton("Open…", panel);
  save_ = new QPushButton("Save…", panel);
  teach_ = new QPushButton("Teach move", panel);
  teach_->setToolTip("Add a move to where the robot is now (1 s, sine-ramp); edit it in the table");
  dwell_ = new QPushButton("+ dwell", panel);
  strategy_ = new QPushButton("+ strategy", panel);
  crossing_ = new QPushButton("+ crossing", panel);
  crossing_->setToolTip("Add the singularity crossing (from P0 and back, 0.8 s)");
  remove_ = new QPushButton("Remove", panel);
  up_ = new QPushButton("↑", panel);
  down_ = new QPushButton("↓", panel);
  up_->setToolTip("Move the selected step up");
  down_->setToolTip("Move the selected step down");
  strategy_->setVisible(terms.strategies);
  crossing_->setVisible(terms.crossings);
  table_ = new ProgramStepTable(terms, panel);
  repeat_label_ = new QLabel("repeat", panel);
  repeat_ = new QSpinBox(panel);
  repeat_->setRange(1, config::kMaxProgramRepeat);

  connect(open_, &QPushButton::clicked, this, &ProgramEditor::openRequested);
  connect(save_, &QPushButton::clicked, this, &ProgramEditor::saveRequested);
  connect(teach_, &QPushButton::clicked, this, &ProgramEditor::teachRequested);
  const auto add = [this](QPushButton* button, auto make) {
    connect(button, &QPushButton::clicked, this, [this, make] {
      program_.steps.push_back(make());
      refill();
    });
  };
  add(dwell_, [] {
    Step s;
    s.kind = StepKind::kDwell;
    s.duration = 0.5;
    return s;
  });
  add(strategy_, [] {
    Step s;
    s.kind = StepKind::kStrategy;
    s.strategy = distribution::Strategy::kMinInfinityNorm;
    return s;
  });
  add(crossing_, [] {
    Step s;
    s.kind = StepKind::kCrossing;
    return s;
  });
  connect(remove_, &QPushButton::clicked, this, [this] {
    const int row = table_->currentRow();
    if (row < 0 || row >= static_cast<int>(program_.steps.size())) return;
    program_.steps.erase(program_.steps.begin() + row);
    refill();
  });
  connect(up_, &QPushButton::clicked, this, [this] { moveSelected(-1); });
  connect(down_, &QPushButton::clicked, this, [this] { moveSelected(1); });
  connect(repeat_, &QSpinBox::valueChanged, this, [this](int n) {
    program_.repeat = n;
    emit repeatChanged();
  });
  connect(table_, &ProgramStepTable::stepEdited, this, &ProgramEditor::onStepEdited);
}

void ProgramEditor::layOut(QVBoxLayout* column, int table_stretch) {
  // Two short rows: the panel shares a 560-pixel column on a 1366-pixel screen.
  auto* file_row = new QHBoxLayout;
  for (QPushButton* b : {open_, save_, teach_, dwell_}) file_row->addWidget(b);
  if (terms_.strategies) file_row->addWidget(strategy_);
  if (terms_.crossings) file_row->addWidget(crossing_);
  file_row->addStretch(1);
  column->addLayout(file_row);
  column->addWidget(table_, table_stretch);
  auto* repeat_row = new QHBoxLayout;
  for (QPushButton* b : {remove_, up_, down_}) repeat_row->addWidget(b);
  repeat_row->addSpacing(12);
  repeat_row->addWidget(repeat_label_);
  repeat_row->addWidget(repeat_);
  repeat_row->addStretch(1);
  column->addLayout(repeat_row);
}

void ProgramEditor::setProgram(const program::Program& program) {
  program_ = program;
  repeat_->setValue(program_.repeat);
  refill();
}

void ProgramEditor::append(const Step& step) {
  program_.steps.push_back(step);
  refill();
  table_->selectRow(static_cast<int>(program_.steps.size()) - 1);
}

void ProgramEditor::setEditable(bool editable) {
  for (QPushButton* b : {open_, teach_, dwell_, strategy_, crossing_, remove_, up_, down_})
    b->setEnabled(editable);
  table_->setEditable(editable);
  repeat_->setEnabled(editable);
}

void ProgramEditor::refill() {
  table_->fill(program_);
  emit stepsChanged();
}

void ProgramEditor::moveSelected(int by) {
  const int row = table_->currentRow(), to = row + by;
  const int n = static_cast<int>(program_.steps.size());
  if (row < 0 || to < 0 || to >= n) return;
  std::swap(program_.steps[static_cast<std::size_t>(row)],
            program_.steps[static_cast<std::size_t>(to)]);
  refill();
  table_->selectRow(to);
}

void ProgramEditor::onStepEdited(int row, int column) {
  if (row < 0 || row >= static_cast<int>(program_.steps.size())) return;
  QString problem;
  if (!editStep(program_.steps[static_cast<std::size_t>(row)], column,
                table_->item(row, column)->text().trimmed(), problem))
    return;
  if (!problem.isEmpty())
    emit refused(QString("step %1: %2: not changed").arg(row + 1).arg(problem));
  // Show what the program holds (the old value after a refusal), and what it now predicts.
  const int current = table_->currentRow();
  refill();
  table_->selectRow(current);
}

}  // namespace nacelle::ui
