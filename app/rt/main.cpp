// nacelle-rt: the real-time control process. Owns the drives (a simulated ARCHI), runs the
// control loop on absolute deadlines, keeps the robot safe on its own, and talks to clients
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

#include "config/archi_config.hpp"
#include "config/config_error.hpp"
#include "config/resource_paths.hpp"
#include "drives/simulated_archi_drives.hpp"
#include "link/link_client.hpp"
#include "link/segment.hpp"
#include "loop/periodic_loop.hpp"
#include "loop/rt_setup.hpp"
#include "machine/archi_machine.hpp"
#include "trajectory/archi_paper_move.hpp"

namespace {

std::atomic<bool> g_stop_requested{false};

extern "C" void onSignal(int) {
  g_stop_requested.store(true);
}

nlohmann::json figuresJson(const nacelle::link::TimingFigures& f) {
  return {{"p50", f.p50}, {"p99", f.p99}, {"max", f.max}};
}

/// Non-RT thread: writes the RT's events to the log as they come.
void logEvents(const nacelle::link::Segment& segment, const std::atomic<bool>& done) {
  using nacelle::link::Event;
  nacelle::link::RingReader<nacelle::link::BroadcastRing<Event, nacelle::link::kEventSlots>, Event>
      reader(segment.events, false);
  Event e;
  std::uint64_t reported_missed = 0;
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
    if (reader.missed() != reported_missed) {
      spdlog::warn("event log fell behind: {} events lost", reader.missed() - reported_missed);
      reported_missed = reader.missed();
    }
    if (finishing) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nacelle-rt: Nacelle's real-time control process"};
  std::string robot = "archi", config_file, name = "nacelle", stats_json, home_text;
  double rate = 0.0;
  int cpu = -1, priority = 0;
  app.add_option("--robot", robot, "Robot: archi (dextar to come)")->default_val("archi");
  app.add_option("--config", config_file,
                 "Robot configuration (default resources/robots/<robot>.yaml)");
  app.add_option("--name", name, "Instance name: the segment is /nacelle-NAME")
      ->default_val("nacelle");
  app.add_option("--rate", rate, "Control rate in Hz (default: the config's, 2000 for ARCHI)");
  app.add_option("--cpu", cpu, "Pin the RT thread to this CPU");
  app.add_option("--priority", priority, "SCHED_FIFO priority of the RT thread (1-99; 0: none)");
  app.add_option("--stats-json", stats_json, "Write the timing statistics to FILE on exit");
  app.add_option("--home", home_text,
                 "Start pose of the simulated robot X,Y,THETA (default: the paper's start)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "nacelle-rt: %s\n", e.what());
    return 2;
  }
  // Logs go to stderr: stdout stays free for what a script might read.
  spdlog::set_default_logger(spdlog::stderr_color_mt("nacelle-rt"));
  const auto fail = [](const std::string& message) {
    std::fprintf(stderr, "nacelle-rt: %s\n", message.c_str());
    return 2;
  };
  if (robot != "archi")
    return fail("--robot: '" + robot + "' is not available in nacelle-rt (known: archi)");
  if (priority < 0 || priority > 99)
    return fail("--priority: expected 0-99, got " + std::to_string(priority));
  if (cpu >= static_cast<int>(std::thread::hardware_concurrency()))
    return fail("--cpu: this machine has CPUs 0-" +
                std::to_string(std::thread::hardware_concurrency() - 1));

  nacelle::config::ArchiConfig config;
  try {
    config = nacelle::config::loadArchiConfig(config_file.empty()
                                                  ? nacelle::config::defaultRobotConfig(robot)
                                                  : std::filesystem::path(config_file));
  } catch (const nacelle::config::ConfigError& e) {
    return fail(std::string("robot configuration: ") + e.what());
  }
  if (rate != 0.0) {
    if (!(rate >= 100.0 && rate <= 10000.0)) return fail("--rate: expected 100 to 10000 Hz");
    if (config.control.natural_frequency * 10.0 > rate)
      return fail("--rate: must be at least ten times the controller's natural frequency");
    config.control.rate = rate;
  }
  nacelle::archi::Pose home = nacelle::trajectory::kArchiPaperStart;
  if (!home_text.empty()) {
    double x = 0, y = 0, t = 0;
    char tail = 0;
    if (std::sscanf(home_text.c_str(), "%lf,%lf,%lf%c", &x, &y, &t, &tail) != 3 ||
        !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(t))
      return fail("--home: expected X,Y,THETA, got '" + home_text + "'");
    home = nacelle::archi::Pose(x, y, t);
    const nacelle::archi::PoseVerdict v = nacelle::archi::ArchiWorkspace(config.model).check(home);
    if (!v.ok()) return fail("--home: " + nacelle::archi::describe(v));
  }
  const double period = 1.0 / config.control.rate;
  const std::int64_t period_ns = static_cast<std::int64_t>(std::llround(period * 1e9));

  std::unique_ptr<nacelle::link::SegmentOwner> owner;
  try {
    owner = std::make_unique<nacelle::link::SegmentOwner>(name, nacelle::link::RobotKind::kArchi,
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

  std::atomic<bool> logging_done{false};
  std::thread logger(logEvents, std::cref(segment), std::cref(logging_done));

  // Everything the loop needs is built here, before the RT setup locks it into memory.
  nacelle::drives::SimulatedArchiDrives drives(config.model, config.plant, period, home);
  nacelle::machine::ArchiMachine machine(config, nacelle::machine::MachineSettings{}, segment,
                                         drives);
  const nacelle::loop::RtSetupReport setup = nacelle::loop::setupRealtime(cpu, priority);
  for (const auto& w : setup.warnings) spdlog::warn("{}", w);
  for (const auto& n : setup.notes) spdlog::info("{}", n);
  spdlog::info("nacelle-rt {} running ARCHI at {:.0f} Hz as {} (pid {})", NACELLE_VERSION,
               config.control.rate, owner->path(), segment.header.rt_pid);

  nacelle::loop::LoopStatistics stats;
  nacelle::machine::CycleTiming timing;
  bool stopping = false;
  std::uint64_t stop_cycle = 0;
  nacelle::loop::runPeriodic(
      period_ns, stats,
      [&](std::int64_t now_ns, double latency_us, double compute_us,
          nacelle::loop::LoopStatistics& s) {
        timing.wake_latency_us = latency_us;
        timing.compute_us = compute_us;
        timing.overruns = s.overruns;
        if (s.cycles % 200 == 0) {  // percentiles 10 times a second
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
        const bool at_rest = machine.state() == nacelle::link::MachineState::kDisabled ||
                             machine.state() == nacelle::link::MachineState::kFault;
        return !(at_rest && s.cycles > stop_cycle + 2) &&
               s.cycles < stop_cycle + static_cast<std::uint64_t>(2.0 / period);
      });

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
                           {"rate_hz", config.control.rate},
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
