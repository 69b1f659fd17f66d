// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The GUI's link to nacelle-rt: attaches to (or starts) the RT process, heartbeats, reads the
// status block and tells the widgets when the RT is lost or back. Its interface is the GUI
// thread's only; it runs one thread of its own, the heartbeat (beat()), which shares nothing
// with the GUI thread but the client, under client_mutex_.

#include <QObject>
#include <QPointer>
#include <QProcess>
#include <QString>
#include <QTimer>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>
#include <thread>
#include <vector>

#include "link/link_client.hpp"

namespace nacelle::ui {

class RtConnection : public QObject {
  Q_OBJECT

 public:
  struct Options {
    QString name = "nacelle";
    QString robot = "archi";
    QString config;            ///< empty: nacelle-rt's default
    bool attach_only = false;  ///< never start a nacelle-rt
    QString rt_program;        ///< empty: nacelle-rt next to this program
    QString rt_cpu;            ///< --cpu of the started nacelle-rt; empty: its default
    QString rt_priority;       ///< --priority of the started nacelle-rt; empty: its default
  };

  explicit RtConnection(Options options, QObject* parent = nullptr);
  ~RtConnection() override;

  /// Attach, starting nacelle-rt first unless attach_only. Returns at once; connected() follows.
  void start();
  /// Stop the nacelle-rt this GUI started (if any) and start a new one.
  void restart();
  /// The configuration file a (re)started nacelle-rt is given.
  void setConfig(const QString& file) { options_.config = file; }

  /// How long the event loop may stall before the heartbeats stop (the RT's watchdog, 250 ms,
  /// then stops a motion this console owns).
  static constexpr std::int64_t kEventLoopGraceNs = 200'000'000;
  /// How long the RT may be silent before it reads as lost: a late cycle is not a lost RT.
  static constexpr int kRtLostMs = 1000;

  bool connected() const { return client_ != nullptr && alive_; }
  /// Whether a nacelle-rt this console started runs (it stops the robot when the console ends).
  bool startedRt() const { return process_ && process_->state() != QProcess::NotRunning; }
  const link::Status& status() const { return status_; }
  /// A robot's setting (a channel of kind kSetting: ARCHI's "strategy", "preload", DexTAR's
  /// "epsilon", "eta1") or any channel, as the newest sample at the last status read had it;
  /// NaN while unknown (no nacelle-rt, no such channel).
  double setting(std::string_view name) const;
  /// The names of status().experiment's values (read again after a new attach).
  const std::vector<link::ChannelInfo>& reportChannels() const { return report_channels_; }
  /// How this console's motion `id` ended, from its own slot's record (which another client's
  /// motion cannot overwrite): a link::MotionResult, kRunning also while unknown.
  std::uint32_t motionEnded(std::uint64_t id) const {
    if (!client_ || id == 0) return 0;
    return client_->motionResult(status_, id).value_or(0);
  }
  link::LinkClient* client() { return client_.get(); }
  const Options& options() const { return options_; }
  /// pid of the nacelle-rt we talk to, 0 if none.
  qint64 rtPid() const;
  /// What runs the machine: "nacelle-rt", or "HAL rtapi_app" (nacelle-hal, real drives).
  const QString& rtProgram() const { return rt_program_; }
  double rate() const;

  /// E-stop through the segment's e-stop word: needs no slot, no reply, no wait, so it gets
  /// through with the command ring full, every slot taken, or this console not attached.
  /// False only when no nacelle-rt segment can be opened at all.
  bool estop();

  using ReplyHandler = std::function<void(const link::Reply&)>;
  /// Sends `command` and returns at once: the console never waits for nacelle-rt (while it
  /// waited, the window painted nothing and took no click, the E-STOP's included). `done` gets
  /// the reply on the GUI thread, a cycle or two later (a move's check up to ~100 ms); or, if
  /// none came within `timeout_ms` or the link was lost, a rejected reply that says so; or at
  /// once, rejected, if it could not be sent. Never once `context` is destroyed.
  void send(const link::Command& command, QObject* context, ReplyHandler done,
            int timeout_ms = 1000);
  /// Sends `command`, its reply unread (an abort, a jog's ramp down).
  void send(const link::Command& command);
  /// Requests sent and not answered yet.
  std::size_t pendingReplies() const { return pending_.size(); }
  /// How long a reply may keep the console waiting before it says "waiting for nacelle-rt…".
  static constexpr int kWaitingShownMs = 250;
  /// A request has waited kWaitingShownMs for its reply (nacelle-rt slow or stalled).
  bool waiting() const { return waiting_; }

 signals:
  void connectionChanged(bool connected);
  /// waiting() changed.
  void waitingChanged(bool waiting);
  void statusUpdated();
  void message(const QString& text);  ///< for the GUI's own log

 private slots:
  void tick();

 private:
  bool tryAttach();
  void resetClient();
  /// Hands every reply that has come to its request, and a refusal to those out of time.
  void takeReplies();
  /// Answers every request still waiting with a refusal saying `why` (the link is gone).
  void failPending(const char* why);
  void setWaiting(bool waiting);
  struct PendingReply;
  static void deliver(PendingReply& p, const link::Reply& reply);
  /// Heartbeat thread: a GUI thread busy drawing must not look dead to the watchdog. A killed
  /// GUI still stops the robot (the thread dies with it), and jogs stay dead-man from the GUI
  /// thread itself. It beats only while the GUI's event loop has ticked within
  /// kEventLoopGrace: a hung console must not keep a motion alive.
  void beat();

  Options options_;
  std::unique_ptr<link::LinkClient> client_;
  std::unique_ptr<QProcess> process_;
  QTimer timer_;
  link::Status status_{};
  link::TelemetrySample latest_{};  ///< read with status_ (setting())
  bool have_latest_ = false;
  std::vector<link::ChannelInfo> channels_;  ///< of latest_, read again after a new attach
  std::vector<link::ChannelInfo> report_channels_;
  bool alive_ = false;
  int attach_attempts_ = 0;
  QString rt_program_ = "nacelle-rt";
  std::int64_t status_error_reported_ns_ = 0;  ///< when a failed status read was last said
  std::mutex client_mutex_;  // guards client_ between the GUI thread and the heartbeat thread
  std::atomic<bool> stop_beating_{false};
  std::atomic<std::int64_t> last_tick_ns_{0};  ///< CLOCK_MONOTONIC of the last tick()
  std::thread heartbeat_;

  struct PendingReply {
    std::uint64_t id = 0;
    std::int64_t sent_ns = 0;
    std::int64_t deadline_ns = 0;
    bool bound = false;  ///< to a context, whose end cancels the handler
    QPointer<QObject> context;
    ReplyHandler done;
  };
  std::vector<PendingReply> pending_;
  QTimer reply_timer_;  ///< polls for replies, only while some are awaited
  bool waiting_ = false;
};

}  // namespace nacelle::ui
