// SPDX-License-Identifier: GPL-3.0-or-later
// The `nacelle_sim_robot` LinuxCNC HAL realtime component: Nacelle's simulated robot (the
// plants of core/plant) on the other side of the pins, wired to `nacelle` exactly as a board's
// driver would be. Each amplifier follows its enable after `ready-delay` cycles and has an
// `inject-fault` and an `inject-not-ready` input for tests (`halcmd setp`).
//
//   loadrt nacelle_sim_robot robot=ROBOT [config=FILE] [home=X,Y[,THETA]]
//   addf nacelle_sim_robot.update servo-thread     (before nacelle.update: it is the read)
//
// Pins: ARCHI nacelle_sim_robot.drive.N.{force-cmd in, position out, velocity out},
// DexTAR nacelle_sim_robot.motor.N.{torque-cmd in, angle out, velocity out}; both
// ....N.{amp-enable in, amp-ready out, amp-fault out, inject-fault in, inject-not-ready in},
// nacelle_sim_robot.ready-delay (s32 in, cycles). DexTAR's motors have what switch homing needs,
// as a lab's board would: motor.N.home-sw (out, TRUE while the motor's true angle is at or above
// motor.N.home-switch-at, float in, rad; NaN, the default: no switch), motor.N.index-enable (io:
// like hostmot2's encoder, the count restarts at the next index, at the true angles
// motor.N.index-at + 2πk, and the pin goes FALSE), and motor.N.encoder-shift (float in, rad:
// where an incremental encoder powered up, added to the angle out).
#include <hal.h>
#include <rtapi.h>
#include <rtapi_app.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "config/resource_paths.hpp"
#include "hal/hal_pins.hpp"
#include "host/robot_module.hpp"

extern "C" {
char* robot = nullptr;
RTAPI_MP_STRING(robot, "robot: its name, as nacelle-rt --robot takes it")
char* config = nullptr;
RTAPI_MP_STRING(config, "robot configuration file (default: Nacelle's for the robot)")
char* home = nullptr;
RTAPI_MP_STRING(home, "start, as nacelle-rt --home takes it (ARCHI X,Y,THETA, DexTAR X,Y)")
MODULE_LICENSE("GPL");
MODULE_AUTHOR("Nacelle");
MODULE_DESCRIPTION("Nacelle's simulated ARCHI or DexTAR behind HAL pins");
}

namespace {

using namespace nacelle;

constexpr const char* kComponent = "nacelle_sim_robot";

struct AmplifierHalPins {
  hal_float_t* command;         // in
  hal_float_t* position;        // out
  hal_float_t* velocity;        // out
  hal_bit_t* enable;            // in
  hal_bit_t* ready;             // out
  hal_bit_t* fault;             // out
  hal_bit_t* inject_fault;      // in
  hal_bit_t* inject_not_ready;  // in
  hal_bit_t* fault_reset;       // in: a rising edge clears a latched fault whose cause is gone
};

/// DexTAR's switch-homing pins, per motor.
struct HomingHalPins {
  hal_bit_t* home_switch;      // out
  hal_bit_t* index_enable;     // io
  hal_float_t* switch_at;      // in, rad (true angle)
  hal_float_t* index_at;       // in, rad (true angle, every turn)
  hal_float_t* encoder_shift;  // in, rad
};

struct RobotHalPins {
  hal_s32_t* ready_delay;
  AmplifierHalPins amplifiers[nacelle::host::kMaxAmplifiers];
  HomingHalPins homing[nacelle::host::kMaxAmplifiers];
};

struct Robot {
  const nacelle::host::RobotModule* module = nullptr;
  std::unique_ptr<nacelle::host::SimulatedActuators> actuators;
  RobotHalPins* pins = nullptr;
  int count = 0;
  bool homing = false;  ///< its motors have home switches and encoder indexes
  int enabled_cycles[nacelle::host::kMaxAmplifiers] = {};
  bool fault_latched[nacelle::host::kMaxAmplifiers] = {},
       reset_seen[nacelle::host::kMaxAmplifiers] = {};
  bool healthy = true;
  double previous[nacelle::host::kMaxAmplifiers] = {};  ///< true positions at the last period
  /// rad: the encoder's restart at its last index, if armed
  double index_shift[nacelle::host::kMaxAmplifiers] = {};
};

int g_component = -1;
Robot* g_robot = nullptr;

int fail(const std::string& what) {
  return hal::loadFailure(kComponent, what);
}

/// The amplifiers: ready `ready-delay` cycles after the enable, unless faulted or held off;
/// they pass the command only when ready. Returns the force (torque) each one produces.
void amplifiers(Robot& r, double* produced) noexcept {
  const int delay = *r.pins->ready_delay;
  for (int i = 0; i < r.count; ++i) {
    AmplifierHalPins& p = r.pins->amplifiers[i];
    // Like a real amplifier, a fault latches until a reset pulse comes after its cause went.
    const bool reset = *p.fault_reset;
    if (*p.inject_fault)
      r.fault_latched[i] = true;
    else if (reset && !r.reset_seen[i])
      r.fault_latched[i] = false;
    r.reset_seen[i] = reset;
    const bool fault = r.fault_latched[i];
    r.enabled_cycles[i] = *p.enable && !fault ? r.enabled_cycles[i] + 1 : 0;
    const bool ready = r.enabled_cycles[i] > delay && !*p.inject_not_ready && !fault;
    *p.ready = ready;
    *p.fault = fault;
    const double command = *p.command;
    produced[i] = ready && std::isfinite(command) ? command : 0.0;
  }
}

/// What motor `i`'s incremental encoder reads at the true angle `q`.
double encoderAngle(const Robot& r, int i, double q) noexcept {
  return q + *r.pins->homing[i].encoder_shift + r.index_shift[i];
}

/// Motor `i`'s home switch and index at its true angle `q` (the previous one in the robot).
void homingPins(Robot& r, int i, double q) noexcept {
  HomingHalPins& h = r.pins->homing[i];
  const double at = *h.switch_at;
  *h.home_switch = std::isfinite(at) && q >= at;
  if (!*h.index_enable) return;
  // An index mark between the last angle and this one, either way: the count restarts there.
  const double turn = 2.0 * std::numbers::pi;
  const double from = r.previous[i], mark = *h.index_at;
  const double k = std::floor((std::max(from, q) - mark) / turn);
  const double crossing = mark + k * turn;
  if (crossing > std::min(from, q) && crossing <= std::max(from, q)) {
    r.index_shift[i] = -crossing - *h.encoder_shift;
    *h.index_enable = false;
  }
}

/// One period of the robot: the commands of the last cycle in, the encoders out. RT path.
void update(void* arg, long) noexcept {
  Robot& r = *static_cast<Robot*>(arg);
  double produced[nacelle::host::kMaxAmplifiers] = {};
  amplifiers(r, produced);
  if (r.healthy) r.healthy = r.actuators->step(produced);
  double q[nacelle::host::kMaxAmplifiers] = {}, v[nacelle::host::kMaxAmplifiers] = {};
  r.actuators->read(q, v);
  for (int i = 0; i < r.count; ++i) {
    if (r.homing) homingPins(r, i, q[i]);
    *r.pins->amplifiers[i].position = r.homing ? encoderAngle(r, i, q[i]) : q[i];
    *r.pins->amplifiers[i].velocity = v[i];
    r.previous[i] = q[i];
  }
  // A simulation that went wrong is an amplifier fault the machine sees, never silence.
  if (!r.healthy)
    for (int i = 0; i < r.count; ++i) *r.pins->amplifiers[i].fault = true;
}

/// Amplifier `n`'s pins, named as the module says: the machine's command pin, the simulator's
/// position pin.
int newPins(AmplifierHalPins& p, const nacelle::host::RobotModule& module, int n) {
  return hal::PinTable(g_component, kComponent, module.amplifier, n)
      .pins({{HAL_IN, &p.command, module.command_pin},
             {HAL_OUT, &p.position, module.simulator_position_pin},
             {HAL_OUT, &p.velocity, "velocity"},
             {HAL_IN, &p.enable, "amp-enable"},
             {HAL_OUT, &p.ready, "amp-ready"},
             {HAL_OUT, &p.fault, "amp-fault"},
             {HAL_IN, &p.inject_fault, "inject-fault"},
             {HAL_IN, &p.inject_not_ready, "inject-not-ready"},
             {HAL_IN, &p.fault_reset, "amp-fault-reset"}})
      .error();
}

int build() {
  const std::string robot_name = robot != nullptr ? robot : "";
  auto r = std::make_unique<Robot>();
  r->module = nacelle::host::findRobotModule(robot_name);
  if (r->module == nullptr)
    return fail("robot='" + robot_name + "' is not a robot of Nacelle's (" +
                nacelle::host::robotModuleNames(" or ") + ")");
  const nacelle::host::RobotModule& module = *r->module;
  const std::filesystem::path config_path = ::config != nullptr && *::config != '\0'
                                                ? std::filesystem::path(::config)
                                                : config::defaultRobotConfig(robot_name);
  r->count = module.amplifiers;
  r->homing = module.home_switch_pins;
  std::vector<double> start;
  const bool home_given = home != nullptr && *home != '\0';
  if (home_given && !nacelle::host::parseStart(home, module.start_format, start))
    return fail(std::string("home='") + home + "': expected " + std::string(module.start_format));
  try {
    const std::unique_ptr<nacelle::host::RobotSetup> setup = module.load(config_path);
    if (const std::string problem = setup->setStart(start); !problem.empty())
      return fail("home: " + problem);
    r->actuators = setup->simulatedActuators(1.0 / setup->rate());
    if (!r->actuators)
      return fail("home: the simulated " + std::string(module.title) + " cannot start there");
  } catch (const std::exception& e) {
    return fail(std::string("robot configuration: ") + e.what());
  }
  g_component = hal_init(kComponent);
  if (g_component < 0) return fail("hal_init failed");
  r->pins = static_cast<RobotHalPins*>(hal_malloc(sizeof(RobotHalPins)));
  if (r->pins == nullptr) return fail("hal_malloc failed");
  int e = hal::PinTable(g_component, kComponent)
              .pins({{HAL_IN, &r->pins->ready_delay, "ready-delay"}})
              .error();
  for (int i = 0; i < r->count && e == 0; ++i) e = newPins(r->pins->amplifiers[i], module, i + 1);
  for (int i = 0; i < (r->homing ? r->count : 0) && e == 0; ++i) {
    HomingHalPins& h = r->pins->homing[i];
    e = hal::PinTable(g_component, kComponent, module.amplifier, i + 1)
            .pins({{HAL_OUT, &h.home_switch, "home-sw"},
                   {HAL_IO, &h.index_enable, "index-enable"},
                   {HAL_IN, &h.switch_at, "home-switch-at"},
                   {HAL_IN, &h.index_at, "index-at"},
                   {HAL_IN, &h.encoder_shift, "encoder-shift"}})
            .error();
    if (e == 0) {
      *h.switch_at = std::numeric_limits<double>::quiet_NaN();
      *h.index_at = 0.0;
      *h.encoder_shift = 0.0;
      *h.index_enable = false;
      *h.home_switch = false;
    }
  }
  if (e != 0) return fail("cannot create its pins (" + std::to_string(e) + ")");
  *r->pins->ready_delay = 2;
  // The encoders read right from the start, before the first cycle.
  double v[nacelle::host::kMaxAmplifiers] = {};
  r->actuators->read(r->previous, v);
  for (int i = 0; i < r->count; ++i) *r->pins->amplifiers[i].position = r->previous[i];
  e = hal_export_funct("nacelle_sim_robot.update", update, r.get(), 1, 0, g_component);
  if (e != 0) return fail("cannot export its function (" + std::to_string(e) + ")");
  g_robot = r.release();
  hal_ready(g_component);
  return 0;
}

}  // namespace

extern "C" int rtapi_app_main(void) {
  return hal::loadComponent(kComponent, g_component, build);
}

extern "C" void rtapi_app_exit(void) {
  if (g_component >= 0) hal_exit(g_component);
  g_component = -1;
  delete g_robot;
  g_robot = nullptr;
}
