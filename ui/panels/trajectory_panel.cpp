// SPDX-License-Identifier: GPL-3.0-or-later
#include "panels/trajectory_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <cmath>
#include <string>

#include "connection/rt_connection.hpp"
#include "distribution/min_euclidean_norm.hpp"
#include "distribution/min_infinity_norm.hpp"
#include "distribution/two_arm_like.hpp"
#include "link/command_names.hpp"
#include "panels/value_field.hpp"
#include "trajectory/archi_paper_move.hpp"
#include "trajectory/move_check.hpp"
#include "widgets/eliding_combo_box.hpp"
#include "widgets/message_line.hpp"

namespace nacelle::ui {

TrajectoryPanel::TrajectoryPanel(RtConnection& rt, const archi::ArchiModel& model, QWidget* parent)
    : QWidget(parent), rt_(rt), dynamics_(model) {
  auto* form = new QFormLayout(this);
  // Too long for the 270-px column: the box ends it in "…", the tooltip holds it whole.
  auto* preset_box = new ElidingComboBox(this);
  preset_ = preset_box;
  preset_->addItem("archi-paper: (0.95, −0.5, 90°) → (1.35, −0.65, 0°) in 400 ms");
  preset_->addItem("archi-paper-return: back in 400 ms");
  preset_box->setPurpose("The paper's experiment and its return; a slow approach first if needed");
  // The left column is 270 px on a 1366-pixel screen: the list opens wide, the box does not.
  preset_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  preset_->setMinimumContentsLength(12);
  run_preset_ = new QPushButton("Run preset", this);
  loop_ = new QCheckBox("loop (there and back)", this);
  form->addRow("preset", preset_);
  form->addRow(run_preset_, loop_);
  const char* names[3] = {"goal x (m)", "goal y (m)", "goal θ (rad)"};
  const double defaults[3] = {1.2, -0.6, 0.5};
  for (int i = 0; i < 3; ++i) {
    goal_[i] = new QDoubleSpinBox(this);
    goal_[i]->setDecimals(4);
    goal_[i]->setRange(i == 2 ? -100.0 : -2.0, i == 2 ? 100.0 : 3.0);
    goal_[i]->setSingleStep(0.01);
    goal_[i]->setValue(defaults[i]);
    form->addRow(names[i], goal_[i]);
  }
  duration_ = new ValueField("duration", "s", 0.05, 600.0, 2, this);
  duration_->setValue(1.0);
  profile_ = new QComboBox(this);
  profile_->addItems({"sine-ramp", "cycloidal", "quintic"});
  form->addRow("duration", duration_);
  form->addRow("profile", profile_);
  run_move_ = new QPushButton("Move to goal", this);
  validate_ = new QPushButton("Validate", this);
  validate_->setToolTip(
      "Check the move along its whole path (reach, strokes, singularity margins, "
      "drive speeds and forces) without running it");
  abort_ = new QPushButton("Abort", this);
  abort_->setToolTip("Controlled stop of the move under way, then hold");
  form->addRow(run_move_, validate_);
  form->addRow(abort_);
  message_ = new MessageLine(2, this);
  form->addRow(message_);
  connect(run_preset_, &QPushButton::clicked, this, [this] { runPreset(preset_->currentIndex()); });
  connect(run_move_, &QPushButton::clicked, this, &TrajectoryPanel::runMove);
  connect(validate_, &QPushButton::clicked, this, &TrajectoryPanel::validate);
  connect(abort_, &QPushButton::clicked, this, [this] {
    link::Command c{};
    c.type = link::CommandType::kAbort;
    next_loop_preset_ = -1;
    loop_->setChecked(false);
    rt_.send(c);
  });
  connect(&rt_, &RtConnection::statusUpdated, this, &TrajectoryPanel::onStatus);
  for (QDoubleSpinBox* box : goal_)
    connect(box, &QDoubleSpinBox::valueChanged, this, [this] {
      const archi::Pose g = goal();
      emit goalChanged(g.x(), g.y(), g.z());
      if (refusal_shown_) {  // the value it was said of was changed
        message_->clear();
        refusal_shown_ = false;
      }
    });
  // A preset picked is where the robot would go: its goal is the one drawn.
  const auto show_preset = [this](int preset) {
    const archi::Pose& g = preset == 1 ? trajectory::kArchiPaperStart : trajectory::kArchiPaperEnd;
    emit goalChanged(g.x(), g.y(), g.z());
  };
  connect(preset_, &QComboBox::activated, this, show_preset);
  connect(run_preset_, &QPushButton::clicked, this,
          [this, show_preset] { show_preset(preset_->currentIndex()); });
}

void TrajectoryPanel::showRefusal(const QString& text) {
  message_->setTone(MessageLine::Tone::kWarning);
  message_->setText(text);
  refusal_shown_ = true;
}

QString TrajectoryPanel::lastMessage() const {
  return message_->text();
}

archi::Pose TrajectoryPanel::goal() const {
  return {goal_[0]->value(), goal_[1]->value(), goal_[2]->value()};
}

void TrajectoryPanel::runPreset(int preset) {
  // The preset list's names; any other index is sent as a name the robot refuses, saying which
  // presets it has.
  static const char* const kNames[] = {"archi-paper", "archi-paper-return"};
  const std::string name =
      preset == 0 || preset == 1 ? kNames[preset] : "preset " + std::to_string(preset);
  const link::Command c = link::presetCommand(name);
  // The loop's next run is known only once this one is accepted; Abort meanwhile ends it.
  next_loop_preset_ = -1;
  rt_.send(
      c, this,
      [this, preset, name](const link::Reply& r) {
        const bool ok = r.status == link::ReplyStatus::kAccepted;
        showReply(ok, ok ? QString("running %1").arg(QString::fromStdString(name))
                         : QString("refused: %1").arg(r.text));
        if (ok) {
          running_id_ = r.command_id;
          running_what_ = QString::fromStdString(name);
        }
        next_loop_preset_ = ok && loop_->isChecked() ? 1 - preset : -1;
        last_motions_ = rt_.status().motions_completed;
      },
      3000);
}

void TrajectoryPanel::runMove() {
  if (!duration_->acceptable())
    return showRefusal(QString("refused: %1").arg(duration_->problem()));
  link::Command c{};
  c.type = link::CommandType::kMoveTo;
  for (int i = 0; i < 3; ++i) c.pose[i] = goal_[i]->value();
  c.duration = duration_->value();
  c.profile = profile_->currentIndex();
  rt_.send(
      c, this,
      [this](const link::Reply& r) {
        const bool ok = r.status == link::ReplyStatus::kAccepted;
        showReply(ok, ok ? QString("moving") : QString("refused: %1").arg(r.text));
        if (ok) {
          running_id_ = r.command_id;
          running_what_ = "move";
        }
      },
      3000);
}

void TrajectoryPanel::showReply(bool accepted, const QString& text) {
  message_->setTone(accepted ? MessageLine::Tone::kPlain : MessageLine::Tone::kWarning);
  message_->setText(text);
  refusal_shown_ = !accepted;
}

bool TrajectoryPanel::validate() {
  if (!duration_->acceptable()) {
    showRefusal(QString("refused: %1").arg(duration_->problem()));
    return false;
  }
  const link::Status& s = rt_.status();
  const trajectory::CartesianMove move(
      archi::Pose(s.pose[0], s.pose[1], s.pose[2]),
      archi::Pose(goal_[0]->value(), goal_[1]->value(), goal_[2]->value()),
      trajectory::MotionProfile(static_cast<trajectory::ProfileKind>(profile_->currentIndex()),
                                duration_->value()));
  // The strategy and preload nacelle-rt runs (min-2 and none before it says).
  const double preload = rt_.setting("preload"), running = rt_.setting("strategy");
  const distribution::TwoArmLike two_arm(std::isfinite(preload) ? preload : 0.0);
  const distribution::MinEuclideanNorm min2;
  const distribution::MinInfinityNorm min_inf;
  const distribution::ForceDistribution* strategies[] = {&two_arm, &min2, &min_inf};
  const trajectory::MoveVerdict verdict = trajectory::checkMove(
      move, dynamics_,
      *strategies[running >= 0.0 && running <= 2.0 ? static_cast<int>(running) : 1]);
  message_->setTone(verdict.ok() ? MessageLine::Tone::kGood : MessageLine::Tone::kWarning);
  message_->setText(verdict.ok()
                        ? "valid: within every limit"
                        : QString::fromStdString("refused " + trajectory::describe(verdict)));
  refusal_shown_ = !verdict.ok();
  return verdict.ok();
}

void TrajectoryPanel::onStatus() {
  const link::Status& s = rt_.status();
  const bool idle = s.state == link::MachineState::kEnabled;
  // A refusal says why the machine could not do something in the state it was in: once that
  // state has changed it is no longer true (a move refused while another was being checked).
  if (refusal_shown_ && static_cast<int>(s.state) != refused_in_) {
    message_->clear();
    refusal_shown_ = false;
  }
  if (!refusal_shown_) refused_in_ = static_cast<int>(s.state);
  run_preset_->setEnabled(idle);
  run_move_->setEnabled(idle);
  validate_->setEnabled(idle);
  abort_->setEnabled(s.state == link::MachineState::kMoving);
  // "running archi-paper" is true only while it runs: then say how it ended.
  if (const std::uint32_t ended = rt_.motionEnded(running_id_);
      ended != link::MotionResult::kRunning) {
    static const char* kEnded[] = {"", "done", "stopped", "ended by a fault"};
    message_->setTone(ended == link::MotionResult::kDone ? MessageLine::Tone::kPlain
                                                         : MessageLine::Tone::kWarning);
    message_->setText(
        QString("%1: %2").arg(running_what_.isEmpty() ? QString("move") : running_what_,
                              kEnded[std::min<std::uint32_t>(ended, 3)]));
    refusal_shown_ = false;
    running_id_ = 0;
  }
  // Looping: when a preset finishes, start the other one.
  if (next_loop_preset_ >= 0 && idle && s.motions_completed > last_motions_ && loop_->isChecked())
    runPreset(next_loop_preset_);
}

}  // namespace nacelle::ui
