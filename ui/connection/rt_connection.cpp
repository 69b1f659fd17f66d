// SPDX-License-Identifier: GPL-3.0-or-later
#include "connection/rt_connection.hpp"

#include <limits>

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <algorithm>
#include <cstdio>

namespace nacelle::ui {

RtConnection::RtConnection(Options options, QObject* parent)
    : QObject(parent), options_(std::move(options)) {
  // 50 Hz: heartbeats well inside the 250 ms watchdog, status fresh for the operator.
  timer_.setInterval(20);
  connect(&timer_, &QTimer::timeout, this, &RtConnection::tick);
  // A reply comes a cycle or two after its command: polled every millisecond while awaited,
  // so a panel shows it as soon as a blocking wait did.
  reply_timer_.setInterval(1);
  reply_timer_.setTimerType(Qt::PreciseTimer);
  connect(&reply_timer_, &QTimer::timeout, this, &RtConnection::takeReplies);
  heartbeat_ = std::thread(&RtConnection::beat, this);
}

RtConnection::~RtConnection() {
  pending_.clear();  // nobody is left to be told
  stop_beating_ = true;
  heartbeat_.join();
  resetClient();
  if (process_ && process_->state() != QProcess::NotRunning) {
    process_->terminate();  // SIGTERM: a controlled stop, then exit
    process_->waitForFinished(3000);
  }
}

qint64 RtConnection::rtPid() const {
  return client_ ? client_->header().rt_pid : 0;
}

double RtConnection::rate() const {
  return client_ && client_->header().period_ns > 0
             ? 1e9 / static_cast<double>(client_->header().period_ns)
             : 0.0;
}

void RtConnection::beat() {
  while (!stop_beating_.load()) {
    const bool loop_alive =
        link::monotonicNs() - last_tick_ns_.load(std::memory_order_acquire) < kEventLoopGraceNs;
    if (loop_alive) {
      std::lock_guard<std::mutex> lock(client_mutex_);
      if (client_) client_->heartbeat();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void RtConnection::resetClient() {
  {
    std::lock_guard<std::mutex> lock(client_mutex_);
    client_.reset();
  }
  channels_.clear();  // the next nacelle-rt may be another robot's
  report_channels_.clear();
  have_latest_ = false;
  failPending("the link to nacelle-rt was lost before it replied");
}

void RtConnection::start() {
  attach_attempts_ = 0;
  if (!tryAttach() && !options_.attach_only) {
    QString program = options_.rt_program;
    if (program.isEmpty())
      program = QDir(QCoreApplication::applicationDirPath()).filePath("nacelle-rt");
    // It follows this console's life: it stops and exits once we are gone, even by SIGKILL.
    QStringList args = {"--robot",      options_.robot,
                        "--name",       options_.name,
                        "--parent-pid", QString::number(QCoreApplication::applicationPid())};
    if (!options_.config.isEmpty()) args << "--config" << options_.config;
    if (!options_.rt_cpu.isEmpty()) args << "--cpu" << options_.rt_cpu;
    if (!options_.rt_priority.isEmpty()) args << "--priority" << options_.rt_priority;
    process_ = std::make_unique<QProcess>();
    process_->setProcessChannelMode(QProcess::ForwardedErrorChannel);
    process_->start(program, args);
    emit message(QString("starting %1 %2").arg(program, args.join(' ')));
  }
  timer_.start();
}

void RtConnection::restart() {
  // Told before the client goes: readers into its segment (the telemetry, the events, the
  // recorder's thread) let go of it while it is still mapped.
  alive_ = false;
  emit connectionChanged(false);
  resetClient();
  if (process_ && process_->state() != QProcess::NotRunning) {
    process_->terminate();
    process_->waitForFinished(3000);
  }
  process_.reset();
  start();
}

bool RtConnection::tryAttach() {
  try {
    auto client = std::make_unique<link::LinkClient>(options_.name.toStdString());
    // A console for one robot cannot run another: its drawing, plots and commands would all
    // misread the telemetry.
    const QString runs = QString::fromStdString(client->robotName());
    const QString wanted = options_.robot.isEmpty() ? QString("archi") : options_.robot;
    if (runs != wanted) {
      // As people write them; a module's name is its title.
      const auto title = [](const QString& robot) {
        return robot == "archi" ? QString("ARCHI") : robot == "dextar" ? QString("DexTAR") : robot;
      };
      if (attach_attempts_ == 0 || attach_attempts_ % 50 == 0)
        emit message(QString("nacelle-rt '%1' runs %2, this console is for %3: start it with "
                             "--robot %4 (or use another --name)")
                         .arg(options_.name, title(runs), title(wanted), runs));
      resetClient();
      return false;
    }
    {
      std::lock_guard<std::mutex> lock(client_mutex_);
      client_ = std::move(client);
    }
    // The machine may run in nacelle-rt or, on real drives, in LinuxCNC's rtapi_app (HAL).
    QFile comm(QString("/proc/%1/comm").arg(rtPid()));
    const QString process =
        comm.open(QIODevice::ReadOnly) ? QString::fromUtf8(comm.readAll()).trimmed() : QString();
    rt_program_ = process == "rtapi_app" ? QString("HAL rtapi_app") : QString("nacelle-rt");
    emit message(
        QString("attached to %1 '%2' (pid %3)").arg(rt_program_, options_.name).arg(rtPid()));
    return true;
  } catch (const link::LinkError& e) {
    if (attach_attempts_ == 0 || attach_attempts_ % 50 == 0)
      emit message(QString::fromStdString(e.what()));
    resetClient();
    return false;
  }
}

void RtConnection::tick() {
  last_tick_ns_.store(link::monotonicNs(), std::memory_order_release);
  if (!client_) {
    ++attach_attempts_;
    if (!tryAttach()) return;
  }
  if (!client_->heartbeat()) {
    // This process was stopped (or hung) for seconds and another client took its slot.
    emit message(
        "this console's command slot was given to another client while the console "
        "was not running: attaching again");
    // Lost, and said so before the segment is unmapped: every reader into it lets go first
    // (they read unmapped memory otherwise), and attaching again is a new connection.
    if (alive_) {
      alive_ = false;
      emit connectionChanged(false);
    }
    resetClient();
    return;
  }
  const bool alive = client_->rtAlive(std::chrono::milliseconds(kRtLostMs));
  if (alive) {
    try {
      status_ = client_->status();
      // A machine declares its channels just after its segment is made.
      if (channels_.empty()) channels_ = client_->channels();
      if (report_channels_.empty()) report_channels_ = client_->reportChannels();
      have_latest_ = client_->latestSample(latest_);
    } catch (const link::LinkError& e) {
      // The last good status stays; the reason (a scribbled segment) is said, at most every
      // 10 s: a scribbler can make every read fail.
      const std::int64_t now = link::monotonicNs();
      if (now - status_error_reported_ns_ > 10'000'000'000) {
        status_error_reported_ns_ = now;
        emit message(QString::fromStdString(e.what()));
      }
    }
  }
  if (alive != alive_) {
    alive_ = alive;
    emit message(alive ? QString("nacelle-rt '%1' connected").arg(options_.name)
                       : QString("nacelle-rt '%1' LOST").arg(options_.name));
    emit connectionChanged(alive);
    if (!alive) resetClient();  // attach again when a nacelle-rt comes back
  }
  if (alive) emit statusUpdated();
}

double RtConnection::setting(std::string_view name) const {
  const int i = link::channelIndex(channels_, name);
  return have_latest_ && i >= 0 ? latest_.channels[i] : std::numeric_limits<double>::quiet_NaN();
}

bool RtConnection::estop() {
  if (client_) {
    client_->requestEstop();
    return true;
  }
  try {
    // Emergency access: a segment whose header or mode looks wrong still gets the e-stop.
    link::LinkMonitor(options_.name.toStdString(), link::Access::kEmergency).requestEstop();
    return true;
  } catch (const link::LinkError& e) {
    emit message(QString("E-STOP could not reach nacelle-rt: %1").arg(e.what()));
    return false;
  }
}

namespace {

link::Reply refusal(std::uint64_t id, const char* why) {
  link::Reply reply{};
  reply.command_id = id;
  reply.status = link::ReplyStatus::kRejected;
  std::snprintf(reply.text, sizeof reply.text, "%s", why);
  return reply;
}

}  // namespace

void RtConnection::send(const link::Command& command, QObject* context, ReplyHandler done,
                        int timeout_ms) {
  if (!connected()) {
    if (done) done(refusal(0, "not connected to nacelle-rt"));
    return;
  }
  std::uint64_t id = 0;
  try {
    id = client_->send(command);
  } catch (const link::LinkError& e) {
    if (done) done(refusal(0, e.what()));
    return;
  }
  const std::int64_t now = link::monotonicNs();
  pending_.push_back({id, now, now + std::int64_t{timeout_ms} * 1'000'000, context != nullptr,
                      QPointer<QObject>(context), std::move(done)});
  if (!reply_timer_.isActive()) reply_timer_.start();
}

void RtConnection::send(const link::Command& command) {
  send(command, nullptr, nullptr, 1000);
}

void RtConnection::deliver(PendingReply& p, const link::Reply& reply) {
  // A handler bound to a widget gone since is not called.
  if (p.done && (!p.bound || !p.context.isNull())) p.done(reply);
}

void RtConnection::takeReplies() {
  // A handler may send again (a program's next step): each entry leaves `pending_` before its
  // handler runs.
  const auto take = [this](std::size_t k) {
    PendingReply p = std::move(pending_[k]);
    pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(k));
    return p;
  };
  for (int n = 0; client_ && n < 64; ++n) {
    std::optional<link::Reply> reply;
    try {
      reply = client_->takeReply();
    } catch (const link::LinkError&) {
      break;  // the slot was taken: tick() says so and attaches again
    }
    if (!reply) break;
    const auto match = std::find_if(pending_.begin(), pending_.end(), [&](const PendingReply& p) {
      return p.id == reply->command_id;
    });
    if (match == pending_.end()) continue;  // answered late, after its timeout
    PendingReply p = take(static_cast<std::size_t>(match - pending_.begin()));
    deliver(p, *reply);
  }
  const std::int64_t now = link::monotonicNs();
  for (std::size_t k = 0; k < pending_.size();) {
    if (now < pending_[k].deadline_ns) {
      ++k;
      continue;
    }
    PendingReply p = take(k);
    char why[96];
    std::snprintf(why, sizeof why, "no reply from nacelle-rt within %lld ms",
                  static_cast<long long>((now - p.sent_ns) / 1'000'000));
    deliver(p, refusal(p.id, why));
    k = 0;  // its handler may have changed the list
  }
  const bool waiting = std::any_of(pending_.begin(), pending_.end(), [now](const PendingReply& p) {
    return now - p.sent_ns >= std::int64_t{kWaitingShownMs} * 1'000'000;
  });
  setWaiting(waiting);
  if (pending_.empty()) reply_timer_.stop();
}

void RtConnection::failPending(const char* why) {
  std::vector<PendingReply> failed;
  failed.swap(pending_);
  reply_timer_.stop();
  setWaiting(false);
  for (PendingReply& p : failed) deliver(p, refusal(p.id, why));
}

void RtConnection::setWaiting(bool waiting) {
  if (waiting == waiting_) return;
  waiting_ = waiting;
  emit waitingChanged(waiting);
}

}  // namespace nacelle::ui
