// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An identification from the console, as nacelle-ctl identify runs it, never blocking the GUI
// thread: the excitation and the validation run designed on a worker thread from the robot
// config nacelle-rt runs, each run moved to its start, sent (kExcitationSeries, kExcite, which
// nacelle-rt checks before anything moves) and recorded from the telemetry model's frames at
// the full rate, then solved and validated on a worker thread (identification_pipeline). A gap
// in a recording, an abort, an e-stop or a fault ends it saying why; nothing is identified from
// a run that did not end done. GUI thread.

#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <memory>
#include <optional>
#include <vector>

#include "common/identification_pipeline.hpp"
#include "common/machine_excitation.hpp"
#include "link/link_layout.hpp"

namespace nacelle::ui {

class RtConnection;
class TelemetryModel;

class IdentificationRunner : public QObject {
  Q_OBJECT

 public:
  enum class State { kIdle, kDesigning, kDesigned, kRunning, kSolving, kDone, kFailed };

  /// Designs from the config `rt` starts nacelle-rt with (empty: the shipped one for the
  /// robot); a run checks that nacelle-rt runs it. `robot` as --robot takes it: "archi" or
  /// "dextar", the robots whose dynamic models Nacelle identifies.
  IdentificationRunner(RtConnection& rt, TelemetryModel& telemetry, const QString& robot,
                       QObject* parent = nullptr);
  ~IdentificationRunner() override;

  /// Designs both runs (a second or two, on a worker thread); stateChanged() when done.
  void design(unsigned seed, int periods, int validation_periods);
  /// Runs the designed excitation and validation run; false with message() if it cannot start.
  bool run();
  /// Stops the run under way (a controlled stop) and the identification.
  void abort();

  State state() const { return state_; }
  /// What it is doing or why it stopped: "excitation: period 2 of 4".
  QString message() const { return message_; }
  /// The designs' figures: "condition number 4.2; 20 s + 7.4 s of motion".
  QString designSummary() const { return design_summary_; }
  /// Seconds of motion the designed runs take (0 before a design).
  double runSeconds() const;
  /// After kDone: the result.
  const identify::Solved* solved() const { return solved_ ? &*solved_ : nullptr; }
  /// The designed excitation's start and path (x, y in m) for a drawing; empty before a design.
  const std::vector<std::pair<double, double>>& previewPath() const { return preview_path_; }
  /// Writes the identified config to `file` and the report beside it (FILE.report.json); false
  /// with the reason in `why`.
  bool save(const QString& file, QString* why) const;

 signals:
  void stateChanged();
  void progress();

 private:
  struct Designed;
  struct Phase;
  void onStatus();
  void onFrame();
  bool startPhase();
  void sendExcitation();
  void finishPhase();
  void solve();
  void fail(const QString& why);
  void setState(State state);

  RtConnection& rt_;
  TelemetryModel& telemetry_;
  bool dextar_;
  State state_ = State::kIdle;
  QString message_, design_summary_;
  std::shared_ptr<const Designed> designed_;
  std::unique_ptr<Phase> phase_;
  std::uint64_t phase_serial_ = 0;  ///< the phase the replies on their way belong to
  int phase_index_ = 0;             ///< 0 the excitation, 1 the validation run
  std::optional<identify::ExcitationChannels> channels_;  ///< bound when a run starts
  std::vector<std::vector<identify::ExcitationSample>> recorded_;
  std::optional<identify::Solved> solved_;
  std::vector<std::pair<double, double>> preview_path_;
  QFutureWatcher<std::shared_ptr<const Designed>> design_watcher_;
  QFutureWatcher<std::optional<identify::Solved>> solve_watcher_;
  QString solve_problem_;
};

}  // namespace nacelle::ui
