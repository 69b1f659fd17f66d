// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/identification_runner.hpp"

#include <QElapsedTimer>
#include <QFileInfo>
#include <QtConcurrent/QtConcurrentRun>
#include <exception>

#include "common/excitation_file.hpp"
#include "common/machine_excitation.hpp"
#include "config/config_error.hpp"
#include "config/resource_paths.hpp"
#include "connection/rt_connection.hpp"
#include "link/link_names.hpp"
#include "model/telemetry_model.hpp"
#include "trajectory/motion_profile.hpp"

namespace nacelle::ui {

namespace id = identification;

/// Both runs as designed, with the config they were designed from.
struct IdentificationRunner::Designed {
  std::filesystem::path config_file;
  std::optional<config::ArchiConfig> archi;
  std::optional<config::DextarConfig> dextar;
  /// The excitation (0) and the validation run (1), whichever robot: start, series, timing.
  identify::ExcitationFile runs[2];
  identify::IdentifyRun run;
  std::string problem;  ///< why nothing can run; empty when both designs are fit to run
};

/// One run on the machine: to its start, a moment at rest, then the excitation recorded.
struct IdentificationRunner::Phase {
  enum class Stage { kMoving, kSettling, kSending, kExciting, kEnding } stage = Stage::kMoving;
  std::uint64_t motion_id = 0;
  QElapsedTimer clock;
  int ending_frames = 0;
  std::uint32_t period = 0;
  bool gap = false;
};

IdentificationRunner::IdentificationRunner(RtConnection& rt, TelemetryModel& telemetry,
                                           const QString& robot, QObject* parent)
    : QObject(parent), rt_(rt), telemetry_(telemetry), dextar_(robot == "dextar") {
  connect(&rt_, &RtConnection::statusUpdated, this, &IdentificationRunner::onStatus);
  connect(&telemetry_, &TelemetryModel::frameReady, this, &IdentificationRunner::onFrame);
  connect(&rt_, &RtConnection::connectionChanged, this, [this](bool connected) {
    if (!connected && state_ == State::kRunning) fail("nacelle-rt lost");
  });
  connect(
      &design_watcher_, &QFutureWatcher<std::shared_ptr<const Designed>>::finished, this, [this] {
        designed_ = design_watcher_.result();
        if (!designed_->problem.empty()) {
          const QString why = QString::fromStdString(designed_->problem);
          designed_.reset();
          preview_path_.clear();
          message_ = "cannot identify: " + why;
          setState(State::kFailed);
          return;
        }
        preview_path_.clear();
        const identify::ExcitationFile& excitation = designed_->runs[0];
        for (int n = 0; n <= 200; ++n) {
          const double t = excitation.period * n / 200.0;
          if (designed_->archi) {
            const trajectory::CartesianSetpoint sp = identify::archiExcitation(excitation).at(t);
            preview_path_.emplace_back(sp.pose.x(), sp.pose.y());
          } else {
            const control::FiveBarDesired d = identify::fiveBarExcitation(excitation).at(t);
            preview_path_.emplace_back(d.position.x(), d.position.y());
          }
        }
        const double condition = excitation.condition_number;
        double seconds[2];
        for (int k = 0; k < 2; ++k)
          seconds[k] = designed_->runs[k].period * designed_->runs[k].periods;
        design_summary_ = QString(
                              "condition number %1 (≤ %2); %3 s of excitation, then %4 s "
                              "of validation")
                              .arg(condition, 0, 'f', 1)
                              .arg(identify::kMaxConditionNumber, 0, 'f', 0)
                              .arg(seconds[0], 0, 'f', 1)
                              .arg(seconds[1], 0, 'f', 1);
        message_ = "designed: " + design_summary_;
        setState(State::kDesigned);
      });
  connect(&solve_watcher_, &QFutureWatcher<std::optional<identify::Solved>>::finished, this,
          [this] {
            solved_ = solve_watcher_.result();
            if (!solved_) {
              message_ = "cannot identify: " + solve_problem_;
              setState(State::kFailed);
              return;
            }
            message_ = QString("identified: validation error %1 % (nominal model %2 %)")
                           .arg(solved_->validation_error, 0, 'f', 2)
                           .arg(solved_->nominal_error, 0, 'f', 2);
            setState(State::kDone);
          });
}

IdentificationRunner::~IdentificationRunner() {
  design_watcher_.waitForFinished();
  solve_watcher_.waitForFinished();
}

void IdentificationRunner::setState(State state) {
  state_ = state;
  emit stateChanged();
}

double IdentificationRunner::runSeconds() const {
  if (!designed_) return 0.0;
  double total = 0.0;
  for (const identify::ExcitationFile& planned : designed_->runs)
    total += planned.period * planned.periods;
  return total;
}

void IdentificationRunner::design(unsigned seed, int periods, int validation_periods) {
  if (state_ == State::kDesigning || state_ == State::kRunning || state_ == State::kSolving) return;
  designed_.reset();
  solved_.reset();
  message_ = "designing the excitation and the validation run…";
  setState(State::kDesigning);
  const bool dextar = dextar_;
  const QString given = rt_.options().config;
  const std::filesystem::path file = given.isEmpty()
                                         ? config::defaultRobotConfig(dextar ? "dextar" : "archi")
                                         : std::filesystem::path(given.toStdString());
  design_watcher_.setFuture(QtConcurrent::run([file, seed, periods, validation_periods, dextar] {
    auto d = std::make_shared<Designed>();
    d->config_file = file;
    d->run.program = "the console's Identify panel";
    d->run.command = "nacelle console, Identify, seed " + std::to_string(seed);
    d->run.seed = seed;
    d->run.date = identify::todayUtc();
    d->run.periods = periods;
    d->run.validation_periods = validation_periods;
    try {
      if (dextar) {
        d->dextar = config::loadDextarConfig(file);
        for (int k = 0; k < 2; ++k) {
          const id::FiveBarExcitationDesign e = identify::designFiveBar(*d->dextar, d->run, k == 1);
          d->runs[k] = identify::excitationFile(e.excitation, e.condition_number);
        }
      } else {
        d->archi = config::loadArchiConfig(file);
        for (int k = 0; k < 2; ++k) {
          const id::ArchiExcitationDesign e =
              identify::designArchi(d->archi->model, d->run, k == 1);
          d->runs[k] = identify::excitationFile(e.excitation, e.condition_number);
        }
      }
    } catch (const std::exception& e) {
      d->problem = e.what();
    }
    return std::shared_ptr<const Designed>(d);
  }));
}

bool IdentificationRunner::run() {
  if (state_ != State::kDesigned && state_ != State::kDone && state_ != State::kFailed)
    return false;
  if (!designed_) {
    message_ = "design the excitation first";
    emit stateChanged();
    return false;
  }
  const link::Status& s = rt_.status();
  if (!rt_.connected() || s.state != link::MachineState::kEnabled) {
    message_ = QString("enable the robot first (it is %1)")
                   .arg(rt_.connected() ? link::stateName(s.state).data() : "not connected");
    emit stateChanged();
    return false;
  }
  const double limit = designed_->archi ? archi::maxDriveForce(designed_->archi->model)
                                        : designed_->dextar->control.torque_limit;
  if (std::abs(s.drive_limit - limit) > 1e-9 * std::max(1.0, limit)) {
    message_ = QString(
                   "%1 is not the config this nacelle-rt runs (its drive limit is %2, the "
                   "config's %3)")
                   .arg(QString::fromStdString(designed_->config_file.string()))
                   .arg(s.drive_limit)
                   .arg(limit);
    emit stateChanged();
    return false;
  }
  channels_ = designed_->archi ? identify::ExcitationChannels::archi(telemetry_.channels())
                               : identify::ExcitationChannels::fiveBar(telemetry_.channels());
  if (!channels_->missing().empty()) {
    message_ = QString("nacelle-rt publishes no channel %1 to record")
                   .arg(QString::fromStdString(channels_->missing()));
    emit stateChanged();
    return false;
  }
  solved_.reset();
  recorded_.assign(2, {});
  phase_index_ = 0;
  setState(State::kRunning);
  return startPhase();
}

bool IdentificationRunner::startPhase() {
  phase_ = std::make_unique<Phase>();
  const std::uint64_t serial = ++phase_serial_;
  const identify::ExcitationFile& planned = designed_->runs[phase_index_];
  link::Command move{};
  move.type = link::CommandType::kMoveTo;
  for (int i = 0; i < 3; ++i) move.pose[i] = planned.start[i];
  move.duration = identify::approachDuration(rt_.status().pose, planned.start, 0.05);
  move.profile = static_cast<std::int32_t>(trajectory::ProfileKind::kQuintic);
  message_ =
      QString("moving to the %1's start").arg(phase_index_ == 0 ? "excitation" : "validation run");
  emit progress();
  // The reply comes while the window goes on; one to a phase failed or aborted since is
  // nobody's.
  rt_.send(
      move, this,
      [this, serial](const link::Reply& r) {
        if (serial != phase_serial_ || !phase_) return;
        if (r.status != link::ReplyStatus::kAccepted)
          return fail(QString("the move to the %1's start was refused: %2")
                          .arg(phase_index_ == 0 ? "excitation" : "validation run", r.text));
        phase_->motion_id = r.command_id;
      },
      3000);
  return state_ == State::kRunning;
}

void IdentificationRunner::sendExcitation() {
  const identify::ExcitationFile& planned = designed_->runs[phase_index_];
  const std::vector<link::Command> commands = identify::excitationCommands(
      planned.a, planned.b, planned.start, planned.period, planned.periods);
  phase_->stage = Phase::Stage::kSending;
  const std::uint64_t serial = phase_serial_;
  for (std::size_t k = 0; k < commands.size(); ++k) {
    // Sent at once, answered in order; the last, kExcite, once the machine's check of its
    // period is done (ARCHI about 65 ms, DexTAR in the cycle).
    const bool last = k + 1 == commands.size();
    rt_.send(
        commands[k], this,
        [this, serial, last](const link::Reply& r) {
          if (serial != phase_serial_ || !phase_) return;
          const identify::ExcitationFile& run = designed_->runs[phase_index_];
          const char* what = phase_index_ == 0 ? "excitation" : "validation run";
          if (r.status != link::ReplyStatus::kAccepted)
            return fail(QString("the %1 was refused before it moved: %2").arg(what, r.text));
          if (!last) return;
          phase_->motion_id = r.command_id;
          phase_->stage = Phase::Stage::kExciting;
          message_ = QString("%1: %2 period%3 of %4 s running")
                         .arg(what)
                         .arg(run.periods)
                         .arg(run.periods == 1 ? "" : "s")
                         .arg(run.period);
          emit progress();
        },
        2000);
    if (serial != phase_serial_) return;  // refused at once: failed already
  }
}

void IdentificationRunner::onStatus() {
  if (state_ != State::kRunning || !phase_) return;
  const link::Status& s = rt_.status();
  // The phase's motion: false while it runs, or once it failed the run (stopped or faulted).
  const auto ended = [&](const char* what, const char* then) {
    const std::uint32_t result = rt_.motionEnded(phase_->motion_id);
    if (result == link::MotionResult::kRunning) return false;
    if (result == link::MotionResult::kDone) return true;
    fail(result == link::MotionResult::kFaulted
             ? QString("fault: %1").arg(s.fault)
             : QString("%1 was stopped (%2)%3").arg(what, link::stateName(s.state).data(), then));
    return false;
  };
  switch (phase_->stage) {
    case Phase::Stage::kMoving: {
      if (!ended("the move to the start", "")) return;
      phase_->stage = Phase::Stage::kSettling;
      phase_->clock.start();
      return;
    }
    case Phase::Stage::kSettling:
      if (s.state != link::MachineState::kEnabled)
        return fail(QString("the robot left hold (%1)").arg(link::stateName(s.state).data()));
      if (phase_->clock.elapsed() >= 300) sendExcitation();
      return;
    case Phase::Stage::kExciting: {
      if (!ended("the run", ": nothing identified")) return;
      // Its last cycles come in the next frames.
      phase_->stage = Phase::Stage::kEnding;
      phase_->ending_frames = 3;
      return;
    }
    case Phase::Stage::kSending:  // its series and start on their way
    case Phase::Stage::kEnding:
      return;
  }
}

void IdentificationRunner::onFrame() {
  if (state_ != State::kRunning || !phase_) return;
  // From kSending: the excitation's first samples may be read before its reply is.
  if (phase_->stage != Phase::Stage::kSending && phase_->stage != Phase::Stage::kExciting &&
      phase_->stage != Phase::Stage::kEnding)
    return;
  std::vector<identify::ExcitationSample>& samples =
      recorded_[static_cast<std::size_t>(phase_index_)];
  const std::vector<link::TelemetrySample>& batch = telemetry_.batch();
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (batch[i].excitation_period == 0) continue;
    if (!samples.empty() && telemetry_.gapBefore(i)) phase_->gap = true;
    samples.push_back(channels_->read(batch[i]));
  }
  if (!samples.empty() && samples.back().excitation_period != phase_->period) {
    phase_->period = samples.back().excitation_period;
    const identify::ExcitationFile& planned = designed_->runs[phase_index_];
    message_ = QString("%1: period %2 of %3")
                   .arg(phase_index_ == 0 ? "excitation" : "validation run")
                   .arg(phase_->period)
                   .arg(planned.periods);
    emit progress();
  }
  if (phase_->stage == Phase::Stage::kEnding && --phase_->ending_frames <= 0) finishPhase();
}

void IdentificationRunner::finishPhase() {
  const char* what = phase_index_ == 0 ? "the excitation" : "the validation run";
  if (phase_->gap)
    return fail(QString("the console missed telemetry samples during %1 (it was busy): nothing "
                        "identified")
                    .arg(what));
  const std::string gap =
      identify::recordingGap(recorded_[static_cast<std::size_t>(phase_index_)], what);
  if (!gap.empty()) return fail(QString::fromStdString(gap));
  if (++phase_index_ < 2) {
    startPhase();
    return;
  }
  phase_.reset();
  solve();
}

void IdentificationRunner::solve() {
  message_ = "solving…";
  setState(State::kSolving);
  const std::shared_ptr<const Designed> d = designed_;
  const std::vector<std::vector<identify::ExcitationSample>> recorded = recorded_;
  const double period = 1.0 / rt_.rate();
  QString* problem = &solve_problem_;
  solve_watcher_.setFuture(
      QtConcurrent::run([d, recorded, period, problem]() -> std::optional<identify::Solved> {
        try {
          if (d->archi)
            return identify::solveArchi(*d->archi, identify::archiRecording(recorded[0], period),
                                        identify::archiRecording(recorded[1], period));
          return identify::solveFiveBar(*d->dextar, identify::fiveBarRecording(recorded[0], period),
                                        identify::fiveBarRecording(recorded[1], period));
        } catch (const std::exception& e) {
          *problem = QString::fromUtf8(e.what());
          return std::nullopt;
        }
      }));
}

void IdentificationRunner::abort() {
  if (state_ != State::kRunning) return;
  link::Command c{};
  c.type = link::CommandType::kAbort;
  rt_.send(c);
  fail("aborted by the operator: nothing identified");
}

void IdentificationRunner::fail(const QString& why) {
  ++phase_serial_;
  phase_.reset();
  message_ = why;
  setState(State::kFailed);
}

bool IdentificationRunner::save(const QString& file, QString* why) const {
  if (!solved_ || !designed_) {
    *why = "nothing identified to save";
    return false;
  }
  const std::filesystem::path out = file.toStdString();
  std::filesystem::path report = out;
  report.replace_extension(".report.json");
  const identify::ExcitationFile& planned = designed_->runs[0];
  const std::string text = identify::runText(designed_->run, planned.periods, planned.period);
  try {
    if (designed_->archi)
      identify::writeArchiFiles(*solved_, *designed_->archi, designed_->config_file, out, report,
                                designed_->run, text);
    else
      identify::writeFiveBarFiles(*solved_, *designed_->dextar, designed_->config_file, out, report,
                                  designed_->run, text);
  } catch (const std::exception& e) {
    *why = QString::fromUtf8(e.what());
    return false;
  }
  return true;
}

}  // namespace nacelle::ui
