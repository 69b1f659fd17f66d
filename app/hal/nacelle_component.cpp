// SPDX-License-Identifier: GPL-3.0-or-later
// The `nacelle` LinuxCNC HAL realtime component: Nacelle's machine (state machine, controller,
// supervisor, every safety function) in a HAL thread, its drives on HAL pins, its clients on the
// same shared-memory segment /nacelle-NAME as nacelle-rt's.
//
//   loadrt nacelle robot=ROBOT [name=NAME] [config=FILE] [owner=UID] [host=PID]
//                  [timebase=wall|cycles] [velocity=position|feedback] [stall_periods=N]
//   addf nacelle.update servo-thread
//
// Pins (drives numbered as everywhere in Nacelle): ARCHI nacelle.drive.N.{force-cmd,
// position-fb, velocity-fb, amp-enable, amp-ready, amp-fault}, N = 1..4; DexTAR
// nacelle.motor.N.{torque-cmd, angle-fb, velocity-fb, amp-enable, amp-ready, amp-fault},
// N = 1..2, and DexTAR's home-sw (in) and index-enable (io) for switch homing; the machine's
// nacelle.{estop-ok (in: FALSE latches the e-stop), enabled, fault,
// watchdog (toggles every cycle), state, overruns}.
//
// rtapi_app_main (not real time) loads the configuration, creates the segment and the machine
// and exports the pins; any failure unloads with the reason in HAL's log and leaves nothing.
// update() is the RT path: noexcept, no allocation, no lock, no system call but the clock's
// (and, at its first call, the scheduler queries that say what the thread obtained).
// A watcher thread (not real time) watches the host, nacelle-hal (host=, or $NACELLE_HOST_PID):
// once it is gone, however it ended, the machine makes its controlled stop and switches the
// drives off, and enables nothing again; it also keeps the segment's file whole.
#include <hal.h>
#include <rtapi.h>
#include <rtapi_app.h>

#include <sched.h>
#include <sys/fsuid.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "config/config_error.hpp"
#include "config/resource_paths.hpp"
#include "hal/hal_pins.hpp"
#include "host/robot_module.hpp"
#include "link/segment.hpp"
#include "loop/periodic_loop.hpp"

// Module parameters: set by rtapi_app after dlopen(), before rtapi_app_main().
extern "C" {
char* robot = nullptr;
RTAPI_MP_STRING(robot, "robot: its name, as nacelle-rt --robot takes it")
char* name = nullptr;
RTAPI_MP_STRING(name, "instance name: clients attach to /nacelle-NAME (default nacelle)")
char* config = nullptr;
RTAPI_MP_STRING(config, "robot configuration file (default: Nacelle's for the robot)")
int owner = -1;
RTAPI_MP_INT(owner, "uid the segment is given to (default: the user rtapi_app runs as)")
int host = 0;
RTAPI_MP_INT(host,
             "pid of the process hosting this HAL (nacelle-hal; default $NACELLE_HOST_PID): "
             "its death is a controlled stop and drives off")
int stall_periods = 0;
RTAPI_MP_INT(stall_periods,
             "periods the HAL thread may miss while the drives are on before the machine faults "
             "(default 10 with timebase=wall, 200 with timebase=cycles)")
char* timebase = nullptr;
RTAPI_MP_STRING(timebase,
                "how motions advance: wall (the wall clock, a real robot; the default) "
                "or cycles (one period a call, a robot simulated on the same thread)")
char* velocity = nullptr;
RTAPI_MP_STRING(velocity,
                "velocity source: position (differentiated, the default) or feedback "
                "(the velocity-fb pins)")
MODULE_LICENSE("GPL");
MODULE_AUTHOR("Nacelle");
MODULE_DESCRIPTION("Nacelle's machine for ARCHI or DexTAR on HAL pins");
}

namespace {

using namespace nacelle;

constexpr const char* kComponent = "nacelle";  // halcmd finds a module by its component's name

struct AmplifierHalPins {
  hal_float_t* command;
  hal_float_t* position;
  hal_float_t* velocity;
  hal_bit_t* enable;
  hal_bit_t* ready;
  hal_bit_t* fault;
  hal_bit_t* fault_reset;
  hal_bit_t* limit_min;  ///< in: the travel's min-end switch, normally closed (TRUE: not reached)
  hal_bit_t* limit_max;
  hal_bit_t* home;  ///< in (DexTAR): the motor's home switch, TRUE while on it
  /// io (DexTAR): the encoder's index-enable, set TRUE by switch homing with
  /// hardware.home_use_index, cleared by the encoder's driver at the index.
  hal_bit_t* index_enable;
  // Parameters (setp): the board's units against Nacelle's, applied while the drives are off.
  hal_float_t position_scale;   ///< m (rad) per board unit of position-fb, its sign the direction
  hal_float_t position_offset;  ///< m (rad) at a position-fb of 0
  hal_float_t command_scale;    ///< board unit of the command per N (N·m)
};

struct MachineHalPins {
  hal_bit_t* estop_ok;
  hal_bit_t* enabled;
  hal_bit_t* fault;
  hal_bit_t* watchdog;
  hal_s32_t* state;
  hal_u32_t* overruns;
  AmplifierHalPins amplifiers[nacelle::host::kMaxAmplifiers];
};

/// Everything one loaded `nacelle` owns. Built in rtapi_app_main, used by the HAL thread.
struct Instance {
  std::unique_ptr<link::SegmentOwner> segment;
  const nacelle::host::RobotModule* robot = nullptr;
  std::unique_ptr<nacelle::host::RobotSetup> setup;
  std::unique_ptr<nacelle::host::HostedMachine>
      hosted;  ///< ends before the segment its machine uses
  machine::MachineBase* machine = nullptr;
  MachineHalPins* pins = nullptr;
  std::int64_t period_ns = 0;
  std::int64_t previous_ns = -1;
  std::int64_t schedule_origin_ns = 0;  ///< the thread's first deadline, as its calls show it
  double previous_compute_us = 0.0;
  bool first_cycle = true;
  bool memory_locked = false;
  loop::LoopStatistics statistics;
  machine::CycleTiming timing;
  std::string segment_path;
  /// The host watcher's verdict, read by update(): set once, acted on once.
  std::int32_t host_pid = 0;
  std::atomic<bool> host_gone{false};
  bool orphaned = false;
  std::int64_t stall_periods = 10;
  std::atomic<bool> stop_watching{false};
  std::atomic<std::uint32_t> refused_calibrations{0};
  std::thread watcher;

  ~Instance() {
    stop_watching.store(true);
    if (watcher.joinable()) watcher.join();
  }
};

int g_component = -1;
Instance* g_instance = nullptr;

/// rtapi_app runs setuid root with its file-system uid set to the fallback user: a segment it
/// creates would belong to that user, whom its clients (the operator) refuse, and in /dev/shm
/// (sticky) only a file's owner may remove it. With owner= the segment is made and removed as
/// that user. Not RT code.
class AsOwner {
 public:
  AsOwner() : previous_(owner >= 0 ? setfsuid(static_cast<uid_t>(owner)) : -1) {}
  ~AsOwner() {
    if (previous_ >= 0) setfsuid(static_cast<uid_t>(previous_));
  }
  AsOwner(const AsOwner&) = delete;
  AsOwner& operator=(const AsOwner&) = delete;

 private:
  int previous_;
};

/// `rtapi_app exit` (halrun -U) ends the process without rtapi_app_exit(): the segment must
/// not outlive it. Only unlinked here, and only if the file at its path is still ours; the HAL
/// thread may still be using the mapping.
struct SegmentUnlinker {
  ~SegmentUnlinker() {
    if (g_instance == nullptr || g_instance->segment_path.empty()) return;
    AsOwner as_owner;
    if (!g_instance->segment->fileGone()) shm_unlink(g_instance->segment_path.c_str());
  }
} g_unlinker;

std::int64_t monotonicNs() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return loop::toNs(t);
}

int fail(const std::string& format, const std::string& what) {
  return hal::loadFailure(kComponent, format + what);
}

/// Drive `n`'s pins and calibration parameters; the parameters start at the robot
/// configuration's hardware: values (1, 0, 1 without them), which a setp overrides.
int newAmplifierPins(AmplifierHalPins& p, const nacelle::host::RobotModule& robot, int n,
                     const config::DriveSetup& setup) {
  hal::PinTable table(g_component, kComponent, robot.amplifier, n);
  table.pins({{HAL_OUT, &p.command, robot.command_pin},
              {HAL_IN, &p.position, robot.position_pin},
              {HAL_IN, &p.velocity, "velocity-fb"},
              {HAL_OUT, &p.enable, "amp-enable"},
              {HAL_IN, &p.ready, "amp-ready"},
              {HAL_IN, &p.fault, "amp-fault"},
              {HAL_OUT, &p.fault_reset, "amp-fault-reset"},
              {HAL_IN, &p.limit_min, "limit-min"},
              {HAL_IN, &p.limit_max, "limit-max"}});
  if (table.error() != 0) return table.error();
  // A drive without switches leaves them unconnected: closed, never reached.
  *p.limit_min = true;
  *p.limit_max = true;
  // A motor can home on a switch alone; a carriage of ARCHI's closed chain cannot.
  if (robot.home_switch_pins) {
    table.pins({{HAL_IN, &p.home, "home-sw"}, {HAL_IO, &p.index_enable, "index-enable"}});
    if (table.error() != 0) return table.error();
  }
  table.params({{&p.position_scale, "position-scale"},
                {&p.position_offset, "position-offset"},
                {&p.command_scale, "command-scale"}});
  const auto i = static_cast<std::size_t>(n - 1);
  p.position_scale = setup.position_scale[i];
  p.position_offset = setup.position_offset[i];
  p.command_scale = setup.command_scale[i];
  return table.error();
}

/// The calibration parameters as a lab set them, to the amplifiers (used once the drives are
/// off). One the amplifiers refuse (a scale of 0, not a number) is set back to what they keep,
/// so that getp reads what is in force; the watcher thread says which (`refused`: bit i, drive
/// i + 1).
void requestCalibration(Instance& in) noexcept {
  for (int i = 0; i < in.robot->amplifiers; ++i) {
    AmplifierHalPins& p = in.pins->amplifiers[i];
    if (in.hosted->requestCalibration(i, {p.position_scale, p.position_offset, p.command_scale}))
      continue;
    const drives::AmplifierCalibration kept = in.hosted->requestedCalibration(i);
    p.position_scale = kept.position_scale;
    p.position_offset = kept.position_offset;
    p.command_scale = kept.command_scale;
    in.refused_calibrations.fetch_or(1u << i, std::memory_order_release);
  }
}

/// The calibration the amplifiers start with: the configuration's (the parameters' defaults).
std::vector<drives::AmplifierCalibration> startCalibration(int count,
                                                           const config::DriveSetup& setup,
                                                           bool velocity_pins, double period) {
  std::vector<drives::AmplifierCalibration> out(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].position_scale = setup.position_scale[i];
    out[i].position_offset = setup.position_offset[i];
    out[i].command_scale = setup.command_scale[i];
    out[i].velocity_filter = velocity_pins ? 0.0 : 2.0 * period;
  }
  return out;
}

std::vector<drives::AmplifierPins> amplifierPins(int count, MachineHalPins& pins,
                                                 bool velocity_pin) {
  std::vector<drives::AmplifierPins> out(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < out.size(); ++i) {
    AmplifierHalPins& h = pins.amplifiers[i];
    out[i] = {&h.command,
              &h.position,
              velocity_pin ? &h.velocity : nullptr,
              &h.enable,
              &h.ready,
              &h.fault,
              &h.fault_reset,
              &h.limit_min,
              &h.limit_max,
              h.home != nullptr ? &h.home : nullptr,
              h.index_enable != nullptr ? &h.index_enable : nullptr};
  }
  return out;
}

/// The HAL thread's function: one machine cycle. RT path.
void update(void* arg, long period) noexcept {
  auto& in = *static_cast<Instance*>(arg);
  MachineHalPins& pins = *in.pins;
  const std::int64_t now = monotonicNs();
  if (in.first_cycle) {
    // What the thread obtained, asked once of the kernel (rtapi_is_realtime() says what was
    // asked for, not what came): the status bar and nacelle-hal report it.
    in.first_cycle = false;
    sched_param param{};
    const bool fifo = sched_getscheduler(0) == SCHED_FIFO && sched_getparam(0, &param) == 0;
    cpu_set_t cpus;
    CPU_ZERO(&cpus);
    const bool pinned = sched_getaffinity(0, sizeof cpus, &cpus) == 0 && CPU_COUNT(&cpus) == 1;
    const std::uint32_t flags = (fifo ? link::kRtFifo : 0u) | (pinned ? link::kRtPinned : 0u) |
                                (in.memory_locked ? link::kRtMemoryLocked : 0u);
    const int cpu = pinned ? sched_getcpu() : -1;
    in.machine->setRealtime(flags, fifo ? param.sched_priority : 0, cpu);
    in.period_ns = period;
  }
  // HAL's thread sleeps to absolute deadlines, one period apart, and runs the calls a stall
  // swallowed back to back: the wake-up latency is this call's lateness against that schedule
  // (its earliest call sets the schedule's origin), as nacelle-rt measures its own; a gap of
  // two periods or more is a stall, counted in the periods it swallowed.
  const std::int64_t offset = now - static_cast<std::int64_t>(in.statistics.cycles) * in.period_ns;
  if (in.previous_ns < 0 || offset < in.schedule_origin_ns) in.schedule_origin_ns = offset;
  double latency_us = 1e-3 * static_cast<double>(offset - in.schedule_origin_ns);
  if (in.previous_ns >= 0) {
    const std::int64_t gap = now - in.previous_ns;
    if (gap >= 2 * in.period_ns) {
      const std::int64_t missed = gap / in.period_ns - 1;
      in.statistics.overruns += static_cast<std::uint64_t>(missed);
      // The stall counts once, as its own lateness, and the schedule starts again at this
      // call: a stopped thread (halcmd stop) runs none of the calls it swallowed, and
      // against the old schedule every later call would read as late as the stall (a 9 s
      // stop read p50 = p99 = 9.4 s for good). A thread that catches up brings the origin
      // back down through the min above.
      latency_us = 1e-3 * static_cast<double>(gap - in.period_ns);
      in.schedule_origin_ns = offset;
      if (missed >= in.stall_periods) in.machine->threadStalled(gap);
    }
  }
  in.previous_ns = now;
  in.statistics.wake_latency.record(latency_us);
  in.timing.wake_latency_us = latency_us;
  in.timing.compute_us = in.previous_compute_us;
  in.timing.overruns = in.statistics.overruns;
  const std::uint64_t every = static_cast<std::uint64_t>(100'000'000 / in.period_ns) + 1;
  if (in.statistics.cycles % every == 0) {
    in.timing.wake_latency = in.statistics.wake_latency.figures();
    in.timing.compute = in.statistics.compute.figures();
  }

  if (!in.orphaned && in.host_gone.load(std::memory_order_acquire)) {
    in.orphaned = true;
    in.machine->orphan();
  }
  requestCalibration(in);
  in.machine->setEstopChain(*pins.estop_ok);
  in.machine->cycle(now, in.timing);
  const link::MachineState state = in.machine->state();
  *pins.enabled = !in.machine->drivesOff();
  *pins.fault = state == link::MachineState::kFault;
  *pins.state = static_cast<rtapi_s32>(state);
  *pins.watchdog = !*pins.watchdog;
  *pins.overruns = static_cast<rtapi_u32>(in.statistics.overruns);
  ++in.statistics.cycles;
  in.previous_compute_us = 1e-3 * static_cast<double>(monotonicNs() - now);
  in.statistics.compute.record(in.previous_compute_us);
}

/// The watcher thread: every 5 ms whether the host lives (a SIGKILLed nacelle-hal is a zombie
/// until its parent reaps it, and a zombie has died), a few times a second the segment's file.
/// Not RT: it runs beside the HAL thread and only sets a flag that update() reads.
/// The watcher's words: rtapi_app's master sends rtapi_print_msg to syslog once it runs on its
/// own, where nobody looks; its stderr is the HAL log nacelle-hal gave it.
void say(const char* format, ...) __attribute__((format(printf, 1, 2)));
void say(const char* format, ...) {
  va_list args;
  va_start(args, format);
  std::fprintf(stderr, "%s: ", kComponent);
  std::vfprintf(stderr, format, args);
  std::fputc('\n', stderr);
  std::fflush(stderr);
  va_end(args);
}

void watchHost(Instance& in) {
  using namespace std::chrono_literals;
  int round = 0;
  bool said_file = false;
  while (!in.stop_watching.load()) {
    if (in.host_pid > 0 && !in.host_gone.load() && !link::processAlive(in.host_pid)) {
      in.host_gone.store(true, std::memory_order_release);
      say("its host nacelle-hal (pid %d) is gone without unloading HAL: controlled stop, "
          "drives off; nothing enables this machine again. Start nacelle-hal again: it cleans "
          "this HAL up",
          in.host_pid);
    }
    if (const std::uint32_t refused = in.refused_calibrations.exchange(0); refused != 0)
      for (int i = 0; i < nacelle::host::kMaxAmplifiers; ++i)
        if ((refused & (1u << i)) != 0)
          say("%s.%d: a position-scale or command-scale of 0, or a calibration parameter that "
              "is not a number, is refused: its parameters are back at what is in force",
              in.robot->amplifier, i + 1);
    if (++round % 40 == 0) {
      AsOwner as_owner;
      if (in.segment->keepWhole())
        say("%s was truncated by another process: its size is restored", in.segment_path.c_str());
      if (!said_file && in.segment->fileGone()) {
        said_file = true;
        in.host_gone.store(true, std::memory_order_release);
        say("/dev/shm%s was removed by another process: no client can reach this machine, the "
            "e-stop included: controlled stop, drives off",
            in.segment_path.c_str());
      }
    }
    std::this_thread::sleep_for(5ms);
  }
}

bool memoryLocked() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmLck:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10) > 0;
  return false;
}

int build() {
  const std::string robot_name = robot != nullptr ? robot : "";
  const nacelle::host::RobotModule* module = nacelle::host::findRobotModule(robot_name);
  if (module == nullptr)
    return fail("robot=", "'" + robot_name + "' is not a robot of Nacelle's (" +
                              nacelle::host::robotModuleNames(" or ") + ")");
  const std::string instance = name != nullptr && *name != '\0' ? name : "nacelle";
  const std::string velocity_source =
      velocity != nullptr && *velocity != '\0' ? velocity : "position";
  if (velocity_source != "position" && velocity_source != "feedback")
    return fail("velocity=", "'" + velocity_source + "': expected position or feedback");
  const bool velocity_pins = velocity_source == "feedback";
  const std::string clock_name = timebase != nullptr && *timebase != '\0' ? timebase : "wall";
  if (clock_name != "wall" && clock_name != "cycles")
    return fail("timebase=", "'" + clock_name + "': expected wall or cycles");
  const machine::MachineBase::Clock machine_clock = clock_name == "wall"
                                                        ? machine::MachineBase::Clock::kWallClock
                                                        : machine::MachineBase::Clock::kCycles;
  const std::filesystem::path config_path = ::config != nullptr && *::config != '\0'
                                                ? std::filesystem::path(::config)
                                                : config::defaultRobotConfig(robot_name);
  auto in = std::make_unique<Instance>();
  in->robot = module;
  try {
    in->setup = module->load(config_path);
  } catch (const std::exception& e) {
    return fail("robot configuration: ", e.what());
  }
  const double rate = in->setup->rate();
  in->period_ns = static_cast<std::int64_t>(1e9 / rate);
  try {
    AsOwner as_owner;
    in->segment =
        std::make_unique<link::SegmentOwner>(instance, module->name, in->period_ns);
  } catch (const std::exception& e) {
    return fail("name=" + instance + ": ", e.what());
  }
  in->segment_path = in->segment->path();
  in->stall_periods = stall_periods > 0                                          ? stall_periods
                      : machine_clock == machine::MachineBase::Clock::kWallClock ? 10
                                                                                 : 200;
  in->host_pid = ::host;
  if (in->host_pid == 0)
    if (const char* env = std::getenv("NACELLE_HOST_PID"); env != nullptr)
      in->host_pid = static_cast<std::int32_t>(std::strtol(env, nullptr, 10));
  if (in->host_pid < 0 || (in->host_pid > 0 && !link::processAlive(in->host_pid)))
    return fail("host=", std::to_string(in->host_pid) + ": no such process");
  in->segment->segment().header.host_pid = in->host_pid;

  g_component = hal_init(kComponent);
  if (g_component < 0) return fail("", "hal_init failed (a second nacelle in this HAL?)");
  in->pins = static_cast<MachineHalPins*>(hal_malloc(sizeof(MachineHalPins)));
  if (in->pins == nullptr) return fail("", "hal_malloc failed");
  // The pins a robot has not (ARCHI's home-sw, index-enable) stay null: optional to the
  // amplifiers.
  std::memset(static_cast<void*>(in->pins), 0, sizeof(MachineHalPins));
  MachineHalPins& p = *in->pins;
  int r = hal::PinTable(g_component, kComponent)
              .pins({{HAL_IN, &p.estop_ok, "estop-ok"},
                     {HAL_OUT, &p.enabled, "enabled"},
                     {HAL_OUT, &p.fault, "fault"},
                     {HAL_OUT, &p.watchdog, "watchdog"},
                     {HAL_OUT, &p.state, "state"},
                     {HAL_OUT, &p.overruns, "overruns"}})
              .error();
  const config::DriveSetup& hardware = in->setup->hardware();
  for (int i = 0; i < module->amplifiers && r == 0; ++i)
    r = newAmplifierPins(p.amplifiers[i], *module, i + 1, hardware);
  if (r != 0) return fail("", "cannot create its pins (" + std::to_string(r) + ")");
  *p.estop_ok = false;  // fail-safe: an unconnected chain is an open one
  const double period = 1.0 / rate;
  in->hosted = in->setup->onPins(
      in->segment->segment(), amplifierPins(module->amplifiers, p, velocity_pins),
      startCalibration(module->amplifiers, hardware, velocity_pins, period), period);
  if (!in->hosted)
    return fail("robot=", robot_name + " runs on simulated drives only (nacelle-rt), not on pins");
  in->machine = &in->hosted->machine();
  in->machine->setClock(machine_clock);
  in->machine->watchSegmentFile(in->segment->guard());
  in->memory_locked = memoryLocked();
  r = hal_export_funct("nacelle.update", update, in.get(), 1, 0, g_component);
  if (r != 0) return fail("", "cannot export nacelle.update (" + std::to_string(r) + ")");
  in->watcher = std::thread(watchHost, std::ref(*in));
  g_instance = in.release();
  rtapi_print_msg(RTAPI_MSG_INFO,
                  "%s: %s at %.0f Hz on /dev/shm%s; addf %s.update to a thread of that period\n",
                  kComponent, std::string(module->title).c_str(), rate,
                  g_instance->segment_path.c_str(), kComponent);
  hal_ready(g_component);
  return 0;
}

}  // namespace

extern "C" int rtapi_app_main(void) {
  AsOwner as_owner;  // a failed load removes the segment it made
  return hal::loadComponent(kComponent, g_component, build);
}

extern "C" void rtapi_app_exit(void) {
  if (g_component >= 0) hal_exit(g_component);  // the thread no longer calls update()
  g_component = -1;
  AsOwner as_owner;
  delete g_instance;  // the machine, then the segment (unlinked)
  g_instance = nullptr;
}
