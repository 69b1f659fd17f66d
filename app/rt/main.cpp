// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-rt: the real-time control process. Owns the drives (a simulated ARCHI or DexTAR), runs
// the control loop on absolute deadlines, keeps the robot safe on its own, and talks to clients
// only through the shared-memory segment /nacelle-NAME.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <thread>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/command_line.hpp"
#include "config/archi_config.hpp"
#include "config/config_error.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "control/control_rate.hpp"
#include "drive_backend.hpp"
#include "licence.hpp"
#include "link/link_client.hpp"
#include "link/segment.hpp"
#include "loop/periodic_loop.hpp"
#include "loop/rt_setup.hpp"
#include "machine/archi_machine.hpp"
#include "machine/dextar_machine.hpp"
#include "trajectory/archi_paper_move.hpp"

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

/// The RT loop around either robot's machine until a signal's controlled stop has ended.
template <class Machine>
void runLoop(Machine& machine, std::int64_t period_ns, double period,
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

/// X,Y[,THETA] numbers of --home.
bool parseHome(const std::string& text, int count, double* out) {
  char tail = 0;
  const int n = count == 3
                    ? std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &out[0], &out[1], &out[2], &tail)
                    : std::sscanf(text.c_str(), "%lf,%lf%c", &out[0], &out[1], &tail);
  if (n != count) return false;
  for (int i = 0; i < count; ++i)
    if (!std::isfinite(out[i])) return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nacelle-rt: Nacelle's real-time control process"};
  app.set_version_flag("--version", "nacelle-rt " NACELLE_VERSION "\n" NACELLE_LICENCE_NOTICE);
  std::string robot = "archi", config_file, name = "nacelle", stats_json, home_text, drives_option;
  double rate = 0.0;
  int cpu = nacelle::loop::defaultCpu(), priority = nacelle::loop::kDefaultPriority;
  app.add_option("--robot", robot, "Robot: archi or dextar")->default_val("archi");
  app.add_option("--config", config_file,
                 "Robot configuration (default resources/robots/<robot>.yaml)");
  app.add_option("--name", name, "Instance name: the segment is /nacelle-NAME")
      ->default_val("nacelle");
  app.add_option("--rate", rate,
                 "Control rate in Hz (default: the config's, 2000 for ARCHI, 1000 for DexTAR)");
  app.add_option("--cpu", cpu, "Pin the RT thread to this CPU (default the last one; -1: none)");
  app.add_option("--priority", priority,
                 "SCHED_FIFO priority of the RT thread (1-99, default 80; 0: none)");
  app.add_option("--drives", drives_option,
                 "Drives: sim (simulated, the default) or hal (refused with how to run it: a real "
                 "robot runs in LinuxCNC's HAL, nacelle-hal); default the config's "
                 "hardware.backend");
  app.add_option("--stats-json", stats_json, "Write the timing statistics to FILE on exit");
  std::int32_t parent_pid = 0;
  app.add_option("--parent-pid", parent_pid,
                 "Stop and exit when process PID ends (the console that started this one)");
  app.add_option("--home", home_text,
                 "Start of the simulated robot: ARCHI X,Y,THETA (default the paper's start), "
                 "DexTAR X,Y (default the crossing's start 0,0.15)");
  if (const auto status = nacelle::app::parseCommandLine(app, argc, argv, "nacelle-rt"))
    return *status;
  // Logs go to stderr: stdout stays free for what a script might read.
  spdlog::set_default_logger(spdlog::stderr_color_mt("nacelle-rt"));
  const auto fail = [](const std::string& message) {
    std::fprintf(stderr, "nacelle-rt: %s\n", message.c_str());
    return 2;
  };
  if (robot != "archi" && robot != "dextar")
    return fail("--robot: unknown robot '" + robot + "' (known: archi, dextar)");
  const bool dextar = robot == "dextar";
  if (priority < 0 || priority > 99)
    return fail("--priority: expected 0-99, got " + std::to_string(priority));
  if (cpu < -1 || cpu > nacelle::loop::defaultCpu())
    return fail("--cpu: expected a CPU of this machine, 0-" +
                std::to_string(nacelle::loop::defaultCpu()) + " (or -1 for none), got " +
                std::to_string(cpu));
  if (app.count("--parent-pid") > 0 && !nacelle::link::processAlive(parent_pid))
    return fail("--parent-pid: no process " + std::to_string(parent_pid));
  if (app.count("--home") > 0 && home_text.empty())
    return fail(std::string("--home: expected ") + (dextar ? "X,Y" : "X,Y,THETA") + ", got ''");
  if (app.count("--config") > 0 && config_file.empty())
    return fail("--config: expected a file, got ''");
  const std::filesystem::path config_path = config_file.empty()
                                                ? nacelle::config::defaultRobotConfig(robot)
                                                : std::filesystem::path(config_file);

  nacelle::config::ArchiConfig archi_config;
  nacelle::config::DextarConfig dextar_config;
  try {
    if (dextar)
      dextar_config = nacelle::config::loadDextarConfig(config_path);
    else
      archi_config = nacelle::config::loadArchiConfig(config_path);
  } catch (const nacelle::config::ConfigError& e) {
    return fail(std::string("robot configuration: ") + e.what());
  }
  nacelle::config::DriveBackend backend{};
  std::string backend_problem;
  if (!nacelle::rt_app::chooseBackend(
          drives_option, dextar ? dextar_config.hardware.backend : archi_config.hardware.backend,
          backend, backend_problem))
    return fail(backend_problem);
  double& control_rate = dextar ? dextar_config.control.rate : archi_config.control.rate;
  const double natural_frequency =
      dextar ? dextar_config.control.natural_frequency : archi_config.control.natural_frequency;
  if (rate != 0.0) {
    switch (nacelle::control::controlRateProblem(rate, natural_frequency)) {
      case nacelle::control::ControlRateProblem::kOutOfRange:
        return fail("--rate: expected 100 to 10000 Hz");
      case nacelle::control::ControlRateProblem::kTooSlowForGains:
        return fail("--rate: must be at least ten times the controller's natural frequency");
      case nacelle::control::ControlRateProblem::kNone:
        break;
    }
    control_rate = rate;
  }
  nacelle::archi::Pose archi_home = nacelle::trajectory::kArchiPaperStart;
  nacelle::five_bar::Point dextar_home(0.0, 0.15);
  if (!home_text.empty()) {
    double v[3] = {};
    if (!parseHome(home_text, dextar ? 2 : 3, v))
      return fail(std::string("--home: expected ") + (dextar ? "X,Y" : "X,Y,THETA") + ", got '" +
                  home_text + "'");
    if (dextar)
      dextar_home = nacelle::five_bar::Point(v[0], v[1]);
    else
      archi_home = nacelle::archi::Pose(v[0], v[1], v[2]);
  }
  // The default start too: with another geometry in --config the simulated robot would start
  // where no pose explains its drives, a fault that neither reset nor enable ever clears.
  const std::string home_is =
      home_text.empty() ? "the simulated robot's start (the default; give --home): " : "--home: ";
  if (dextar) {
    nacelle::five_bar::Joints q;
    const nacelle::five_bar::FiveBarKinematics k(dextar_config.model);
    if (!k.inverse(dextar_home, q))
      return fail(home_is + "(" + std::to_string(dextar_home.x()) + ", " +
                  std::to_string(dextar_home.y()) + ") m is out of DexTAR's reach");
    if (k.delta(dextar_home, q) <= 0.0)
      return fail(home_is + "the robot starts in assembly mode +1, above the singular curve");
  } else {
    const nacelle::archi::PoseVerdict verdict =
        nacelle::archi::ArchiWorkspace(archi_config.model).check(archi_home);
    if (!verdict.ok()) return fail(home_is + nacelle::archi::describe(verdict));
  }
  const double period = 1.0 / control_rate;
  const std::int64_t period_ns = static_cast<std::int64_t>(std::llround(period * 1e9));

  std::unique_ptr<nacelle::link::SegmentOwner> owner;
  try {
    owner = std::make_unique<nacelle::link::SegmentOwner>(
        name, dextar ? nacelle::link::RobotKind::kDextar : nacelle::link::RobotKind::kArchi,
        period_ns);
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
  std::thread logger(keepHouse, std::ref(*owner), std::cref(logging_done), parent_pid,
                     std::cref(house_machine));

  // Everything the loop needs is built here, before the RT setup locks it into memory.
  std::unique_ptr<nacelle::drives::DriveInterface> archi_drives;
  std::unique_ptr<nacelle::machine::ArchiMachine> archi_machine;
  std::unique_ptr<nacelle::drives::MotorInterface> dextar_motors;
  std::unique_ptr<nacelle::machine::DextarMachine> dextar_machine;
  if (dextar) {
    dextar_motors = nacelle::rt_app::makeDextarMotors(backend, dextar_config, period, dextar_home);
    dextar_machine = std::make_unique<nacelle::machine::DextarMachine>(
        dextar_config, nacelle::machine::DextarMachineSettings{}, segment, *dextar_motors);
  } else {
    archi_drives = nacelle::rt_app::makeArchiDrives(backend, archi_config, period, archi_home);
    archi_machine = std::make_unique<nacelle::machine::ArchiMachine>(
        archi_config, nacelle::machine::MachineSettings{}, segment, *archi_drives);
  }
  house_machine.store(dextar
                          ? static_cast<const nacelle::machine::MachineBase*>(dextar_machine.get())
                          : archi_machine.get(),
                      std::memory_order_release);
  const nacelle::loop::RtSetupReport setup = nacelle::loop::setupRealtime(cpu, priority);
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
  if (dextar) {
    dextar_machine->setRealtime(rt_flags, setup.priority, setup.cpu);
    dextar_machine->watchSegmentFile(owner->guard());
    dextar_machine->setCommissioning(dextar_config.hardware.commissioning);
    if (dextar_config.hardware.reference_homing)
      dextar_machine->requireHoming(dextar_config.hardware.switch_homing
                                        ? nacelle::link::HomingMethod::kSwitches
                                        : nacelle::link::HomingMethod::kReferencePose);
  } else {
    archi_machine->setRealtime(rt_flags, setup.priority, setup.cpu);
    archi_machine->watchSegmentFile(owner->guard());
    archi_machine->setCommissioning(archi_config.hardware.commissioning);
    if (archi_config.hardware.reference_homing) archi_machine->requireHoming();
  }
  for (const auto& n : setup.notes) spdlog::info("{}", n);
  spdlog::info("nacelle-rt {} running {} at {:.0f} Hz as {} (pid {})", NACELLE_VERSION,
               dextar ? "DexTAR" : "ARCHI", control_rate, owner->path(), segment.header.rt_pid);

  nacelle::loop::LoopStatistics stats;
  if (dextar)
    runLoop(*dextar_machine, period_ns, period, stats);
  else
    runLoop(*archi_machine, period_ns, period, stats);

  logging_done.store(true);
  logger.join();
  const nacelle::link::TimingFigures wake = stats.wake_latency.figures(),
                                     compute = stats.compute.figures();
  spdlog::info(
      "stopped after {} cycles: wake-up latency p50 {:.1f} µs, p99 {:.1f} µs, max {:.1f} µs; "
      "compute p99 {:.1f} µs; {} overruns",
      stats.cycles, wake.p50, wake.p99, wake.max, compute.p99, stats.overruns);
  if (!stats_json.empty()) {
    const nlohmann::json j{{"cycles", stats.cycles},
                           {"overruns", stats.overruns},
                           {"robot", robot},
                           {"rate_hz", control_rate},
                           {"wake_latency_us", figuresJson(wake)},
                           {"compute_us", figuresJson(compute)},
                           {"memory_locked", setup.memory_locked},
                           {"pinned", setup.pinned},
                           {"sched_fifo", setup.fifo}};
    std::ofstream out(stats_json);
    out << j.dump(2) << '\n';
    if (!out) {
      spdlog::error("cannot write {}", stats_json);
      return 1;
    }
  }
  return 0;
}
