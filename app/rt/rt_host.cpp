// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-rt's program: owns the drives (a registered robot's, simulated), runs the control loop
// on absolute deadlines, keeps the robot safe on its own, and talks to clients only through the
// shared-memory segment /nacelle-NAME.
#include "rt/rt_host.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <string_view>
#include <thread>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/command_line.hpp"
#include "config/config_error.hpp"
#include "config/resource_paths.hpp"
#include "control/control_rate.hpp"
#include "drive_backend.hpp"
#include "host/robot_module.hpp"
#include "licence.hpp"
#include "link/link_client.hpp"
#include "link/segment.hpp"
#include "loop/periodic_loop.hpp"
#include "loop/rt_setup.hpp"

namespace {

std::atomic<bool> g_stop_requested{false};

extern "C" void onSignal(int) {
  g_stop_requested.store(true);
}

nlohmann::json figuresJson(const nacelle::link::TimingFigures& f) {
  return {{"p50", f.p50}, {"p99", f.p99}, {"max", f.max}};
}

/// Non-RT thread: writes the RT's events to the log as they come, keeps the segment's file
/// whole, and watches what this nacelle-rt cannot run without: the console that started it
/// (`parent_pid` > 0) and the segment's file, without which no client (nor the e-stop) can
/// reach it. Once either is gone, the robot makes a controlled stop and this process exits.
void keepHouse(nacelle::link::SegmentOwner& owner, const std::atomic<bool>& done,
               std::int32_t parent_pid,
               const std::atomic<const nacelle::machine::MachineBase*>& machine) {
  std::uint64_t reported_header_repairs = 0;
  auto next_header_report = std::chrono::steady_clock::now();
  using nacelle::link::Event;
  const nacelle::link::Segment& segment = owner.segment();
  nacelle::link::RingReader<nacelle::link::BroadcastRing<Event, nacelle::link::kEventSlots>, Event>
      reader(segment.events, false);
  Event e;
  std::uint64_t reported_missed = 0, reported_corruptions = 0;
  auto next_corruption_report = std::chrono::steady_clock::now();
  auto next_missed_report = next_corruption_report;
  int round = 0;
  while (true) {
    const bool finishing = done.load();
    while (reader.next(e)) {
      switch (e.level) {
        case nacelle::link::EventLevel::kInfo:
          spdlog::info("[{:.3f} s] {}", e.time, e.text);
          break;
        case nacelle::link::EventLevel::kWarning:
          spdlog::warn("[{:.3f} s] {}", e.time, e.text);
          break;
        case nacelle::link::EventLevel::kError:
          spdlog::error("[{:.3f} s] {}", e.time, e.text);
          break;
      }
    }
    // Summed over a second at most: a scribbled ring can make the reader skip every round.
    if (reader.missed() != reported_missed &&
        std::chrono::steady_clock::now() >= next_missed_report) {
      spdlog::warn("event log fell behind: {} events lost", reader.missed() - reported_missed);
      reported_missed = reader.missed();
      next_missed_report = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    }
    // A scribbler can do this every few µs: said when first seen, then at most every 10 s.
    if (reader.corruptions() != reported_corruptions &&
        std::chrono::steady_clock::now() >= next_corruption_report) {
      spdlog::error(
          "the event ring held values nacelle-rt did not write ({} times so far): another "
          "process is writing into the segment",
          reader.corruptions());
      reported_corruptions = reader.corruptions();
      next_corruption_report = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    }
    // From the machine itself, not its event: a scribbler that overwrote the header has
    // likely scribbled the event ring's indices too.
    if (const nacelle::machine::MachineBase* m = machine.load(std::memory_order_acquire)) {
      const std::uint64_t repairs = m->headerRepairs();
      if (repairs != reported_header_repairs &&
          std::chrono::steady_clock::now() >= next_header_report) {
        next_header_report = std::chrono::steady_clock::now() + std::chrono::seconds(1);
        spdlog::error(
            "segment header overwritten by another process ({} times so far): restored, robot "
            "stopped",
            repairs);
        reported_header_repairs = repairs;
      }
    }
    if (finishing) return;
    if (owner.keepWhole())
      spdlog::error("{}'s file was truncated by another process: its size is restored",
                    owner.path());
    if (parent_pid > 0 && !g_stop_requested.load() && !nacelle::link::processAlive(parent_pid)) {
      spdlog::warn("the console that started this nacelle-rt (pid {}) is gone: stopping",
                   parent_pid);
      g_stop_requested.store(true);
    }
    // Twice a second: a path lookup, not worth doing every 20 ms.
    if (++round % 25 == 0 && !g_stop_requested.load() && owner.fileGone()) {
      spdlog::error(
          "/dev/shm{} was removed (or replaced) by another process: no client can reach this "
          "nacelle-rt any more, the e-stop included: stopping the robot and exiting",
          owner.path());
      g_stop_requested.store(true);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

/// The RT loop around the robot's machine until a signal's controlled stop has ended.
void runLoop(nacelle::machine::MachineBase& machine, std::int64_t period_ns, double period,
             nacelle::loop::LoopStatistics& stats) {
  nacelle::machine::CycleTiming timing;
  bool stopping = false;
  std::uint64_t stop_cycle = 0;
  const std::uint64_t percentile_every =
      static_cast<std::uint64_t>(std::max(1.0, 0.1 / period));  // 10 times a second
  nacelle::loop::runPeriodic(
      period_ns, stats,
      [&](std::int64_t now_ns, double latency_us, double compute_us,
          nacelle::loop::LoopStatistics& s) {
        timing.wake_latency_us = latency_us;
        timing.compute_us = compute_us;
        timing.overruns = s.overruns;
        if (s.cycles % percentile_every == 0) {
          timing.wake_latency = s.wake_latency.figures();
          timing.compute = s.compute.figures();
        }
        machine.cycle(now_ns, timing);
      },
      [&](const nacelle::loop::LoopStatistics& s) {
        if (!stopping && g_stop_requested.load(std::memory_order_relaxed)) {
          stopping = true;
          stop_cycle = s.cycles;
          machine.requestShutdown();
        }
        // After a signal: run until the controlled stop has disabled the drives (at most 2 s).
        if (!stopping) return true;
        const bool at_rest = machine.drivesOff();
        return !(at_rest && s.cycles > stop_cycle + 2) &&
               s.cycles < stop_cycle + static_cast<std::uint64_t>(2.0 / period);
      });
}

/// What nacelle-rt's command line says.
struct Options {
  std::string robot = "archi", config_file, name = "nacelle", stats_json, home_text, drives;
  double rate = 0.0;
  int cpu = nacelle::loop::defaultCpu(), priority = nacelle::loop::kDefaultPriority;
  std::int32_t parent_pid = 0;
  bool home_given = false, config_given = false;
};

void addOptions(CLI::App& app, Options& o) {
  using nacelle::host::robotModules;
  std::string home_help = "Start of the simulated robot:";
  for (const nacelle::host::RobotModule* m : robotModules())
    home_help += std::string(home_help.back() == ':' ? " " : ", ") + std::string(m->title) + " " +
                 std::string(m->start_format) + " (default " + std::string(m->start_default) + ")";
  app.add_option("--robot", o.robot, "Robot: " + nacelle::host::robotModuleNames(" or "))
      ->default_val("archi");
  app.add_option("--config", o.config_file,
                 "Robot configuration (default resources/robots/<robot>.yaml)");
  app.add_option("--name", o.name, "Instance name: the segment is /nacelle-NAME")
      ->default_val("nacelle");
  app.add_option("--rate", o.rate,
                 "Control rate in Hz (default: the robot configuration's control.rate)");
  app.add_option("--cpu", o.cpu, "Pin the RT thread to this CPU (default the last one; -1: none)");
  app.add_option("--priority", o.priority,
                 "SCHED_FIFO priority of the RT thread (1-99, default 80; 0: none)");
  app.add_option("--drives", o.drives,
                 "Drives: sim (simulated, the default) or hal (refused with how to run it: a real "
                 "robot runs in LinuxCNC's HAL, nacelle-hal); default the config's "
                 "hardware.backend");
  app.add_option("--stats-json", o.stats_json, "Write the timing statistics to FILE on exit");
  app.add_option("--parent-pid", o.parent_pid,
                 "Stop and exit when process PID ends (the console that started this one)");
  app.add_option("--home", o.home_text, home_help);
}

int fail(const std::string& message) {
  std::fprintf(stderr, "nacelle-rt: %s\n", message.c_str());
  return 2;
}

/// The robot's configuration, checked against the command line: null after saying why not.
std::unique_ptr<nacelle::host::RobotSetup> loadRobot(const nacelle::host::RobotModule& robot,
                                                     const Options& o) {
  if (o.config_given && o.config_file.empty()) {
    fail("--config: expected a file, got ''");
    return nullptr;
  }
  const std::filesystem::path config_path = o.config_file.empty()
                                                ? nacelle::config::defaultRobotConfig(o.robot)
                                                : std::filesystem::path(o.config_file);
  std::unique_ptr<nacelle::host::RobotSetup> setup;
  try {
    setup = robot.load(config_path);
  } catch (const nacelle::config::ConfigError& e) {
    fail(std::string("robot configuration: ") + e.what());
    return nullptr;
  }
  nacelle::config::DriveBackend backend{};
  std::string backend_problem;
  if (!nacelle::rt_app::chooseBackend(o.drives, setup->hardware().backend, backend,
                                      backend_problem)) {
    fail(backend_problem);
    return nullptr;
  }
  if (o.rate != 0.0) {
    switch (nacelle::control::controlRateProblem(o.rate, setup->naturalFrequency())) {
      case nacelle::control::ControlRateProblem::kOutOfRange:
        fail("--rate: expected 100 to 10000 Hz");
        return nullptr;
      case nacelle::control::ControlRateProblem::kTooSlowForGains:
        fail("--rate: must be at least ten times the controller's natural frequency");
        return nullptr;
      case nacelle::control::ControlRateProblem::kNone:
        break;
    }
    setup->setRate(o.rate);
  }
  std::vector<double> home;
  const std::string expected = "--home: expected " + std::string(robot.start_format);
  if (o.home_given && !nacelle::host::parseStart(o.home_text, robot.start_format, home)) {
    fail(expected + ", got '" + o.home_text + "'");
    return nullptr;
  }
  // The default start too: it may not suit another geometry in --config.
  if (const std::string problem = setup->setStart(home); !problem.empty()) {
    fail((o.home_given ? "--home: " : "the simulated robot's start (the default; give --home): ") +
         problem);
    return nullptr;
  }
  return setup;
}

/// What the RT setup obtained, as the status block's flags; warned about when not all.
std::uint32_t realtimeFlags(const nacelle::loop::RtSetupReport& setup) {
  for (const auto& w : setup.warnings) spdlog::warn("{}", w);
  const std::uint32_t rt_flags = (setup.fifo ? nacelle::link::kRtFifo : 0u) |
                                 (setup.pinned ? nacelle::link::kRtPinned : 0u) |
                                 (setup.memory_locked ? nacelle::link::kRtMemoryLocked : 0u);
  if ((rt_flags & nacelle::link::kRtAll) != nacelle::link::kRtAll)
    spdlog::warn(
        "NOT REAL TIME: {}{}{}— expect late cycles under load (run as root, or with "
        "CAP_SYS_NICE and CAP_IPC_LOCK)",
        setup.fifo ? "" : "no SCHED_FIFO ", setup.pinned ? "" : "not pinned ",
        setup.memory_locked ? "" : "memory not locked ");
  for (const auto& n : setup.notes) spdlog::info("{}", n);
  return rt_flags;
}

/// --stats-json's file; false if it cannot be written.
bool writeStatistics(const Options& o, double rate, const nacelle::loop::LoopStatistics& stats,
                     const nacelle::loop::RtSetupReport& setup) {
  // The slowest cycles and when they ran (at_s counts cycles run: overruns' skipped periods
  // not included): the first cycle's cold caches, a move's start, or anywhere (the host).
  nlohmann::json slowest = nlohmann::json::array();
  for (const nacelle::loop::SlowCycle& c : stats.slowest)
    slowest.push_back({{"cycle", c.cycle},
                       {"at_s", static_cast<double>(c.cycle) / rate},
                       {"compute_us", c.compute_us}});
  const nlohmann::json j{{"cycles", stats.cycles},
                         {"overruns", stats.overruns},
                         {"robot", o.robot},
                         {"rate_hz", rate},
                         {"wake_latency_us", figuresJson(stats.wake_latency.figures())},
                         {"compute_us", figuresJson(stats.compute.figures())},
                         {"slowest_cycles", slowest},
                         {"memory_locked", setup.memory_locked},
                         {"pinned", setup.pinned},
                         {"sched_fifo", setup.fifo}};
  std::ofstream out(o.stats_json);
  out << j.dump(2) << '\n';
  if (!out) spdlog::error("cannot write {}", o.stats_json);
  return static_cast<bool>(out);
}

}  // namespace

namespace nacelle::rt_app {

int runRtHost(int argc, char** argv) {
  CLI::App app{"nacelle-rt: Nacelle's real-time control process"};
  app.set_version_flag("--version", "nacelle-rt " NACELLE_VERSION "\n" NACELLE_LICENCE_NOTICE);
  Options o;
  addOptions(app, o);
  if (const auto status = nacelle::app::parseCommandLine(app, argc, argv, "nacelle-rt"))
    return *status;
  o.home_given = app.count("--home") > 0;
  o.config_given = app.count("--config") > 0;
  // Logs go to stderr: stdout stays free for what a script might read.
  spdlog::set_default_logger(spdlog::stderr_color_mt("nacelle-rt"));
  const nacelle::host::RobotModule* robot = nacelle::host::findRobotModule(o.robot);
  if (robot == nullptr)
    return fail("--robot: unknown robot '" + o.robot +
                "' (known: " + nacelle::host::robotModuleNames(", ") + ")");
  if (o.priority < 0 || o.priority > 99)
    return fail("--priority: expected 0-99, got " + std::to_string(o.priority));
  if (o.cpu < -1 || o.cpu > nacelle::loop::defaultCpu())
    return fail("--cpu: expected a CPU of this machine, 0-" +
                std::to_string(nacelle::loop::defaultCpu()) + " (or -1 for none), got " +
                std::to_string(o.cpu));
  if (app.count("--parent-pid") > 0 && !nacelle::link::processAlive(o.parent_pid))
    return fail("--parent-pid: no process " + std::to_string(o.parent_pid));
  if (o.home_given && o.home_text.empty())
    return fail("--home: expected " + std::string(robot->start_format) + ", got ''");
  const std::unique_ptr<nacelle::host::RobotSetup> setup = loadRobot(*robot, o);
  if (!setup) return 2;
  const double period = 1.0 / setup->rate();
  const std::int64_t period_ns = static_cast<std::int64_t>(std::llround(period * 1e9));

  std::unique_ptr<nacelle::link::SegmentOwner> owner;
  try {
    owner = std::make_unique<nacelle::link::SegmentOwner>(o.name, robot->name, period_ns);
  } catch (const nacelle::link::LinkError& e) {
    return fail(e.what());
  }
  if (owner->replacedStale())
    spdlog::warn("replaced a stale {} left by a dead nacelle-rt", owner->path());
  nacelle::link::Segment& segment = owner->segment();

  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGHUP, &action, nullptr);  // its terminal closed: a controlled stop, not a crash

  std::atomic<bool> logging_done{false};
  std::atomic<const nacelle::machine::MachineBase*> house_machine{nullptr};
  std::thread logger(keepHouse, std::ref(*owner), std::cref(logging_done), o.parent_pid,
                     std::cref(house_machine));

  // Everything the loop needs is built here, before the RT setup locks it into memory.
  const std::unique_ptr<nacelle::host::HostedMachine> hosted = setup->simulate(segment, period);
  nacelle::machine::MachineBase& machine = hosted->machine();
  house_machine.store(&machine, std::memory_order_release);
  const nacelle::loop::RtSetupReport rt_setup = nacelle::loop::setupRealtime(o.cpu, o.priority);
  machine.setRealtime(realtimeFlags(rt_setup), rt_setup.priority, rt_setup.cpu);
  machine.watchSegmentFile(owner->guard());
  spdlog::info("nacelle-rt {} running {} at {:.0f} Hz as {} (pid {})", NACELLE_VERSION,
               robot->title, setup->rate(), owner->path(), segment.header.rt_pid);

  nacelle::loop::LoopStatistics stats;
  runLoop(machine, period_ns, period, stats);

  logging_done.store(true);
  logger.join();
  const nacelle::link::TimingFigures wake = stats.wake_latency.figures(),
                                     compute = stats.compute.figures();
  spdlog::info(
      "stopped after {} cycles: wake-up latency p50 {:.1f} µs, p99 {:.1f} µs, max {:.1f} µs; "
      "compute p99 {:.1f} µs; {} overruns",
      stats.cycles, wake.p50, wake.p99, wake.max, compute.p99, stats.overruns);
  if (!o.stats_json.empty() && !writeStatistics(o, setup->rate(), stats, rt_setup)) return 1;
  return 0;
}

}  // namespace nacelle::rt_app
