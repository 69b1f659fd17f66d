// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A robot as the RT floor's hosts see it (nacelle-rt's loop, the `nacelle` HAL component): its
// names, its configuration loaded and checked, its machine built on simulated drives or on a
// board's pins. Each robot is one module (archi_module.cpp, dextar_module.cpp) with one line in
// robot_registry.cpp; a host looks the robot up by name and never names one itself.

#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "config/drive_setup.hpp"
#include "drives/pin_amplifiers.hpp"
#include "link/link_layout.hpp"
#include "machine/machine_base.hpp"

namespace nacelle::host {

/// The most amplifiers (drives, motors) a robot has: what a host reserves pins for.
inline constexpr int kMaxAmplifiers = 4;

/// A robot's machine with the drives it runs on: what a host cycles.
class HostedMachine {
 public:
  virtual ~HostedMachine() = default;
  virtual machine::MachineBase& machine() noexcept = 0;
  /// On pins: a lab's calibration of amplifier `i` (HAL's setp), used once the drives are off;
  /// false if refused (a scale of 0, not a number). Simulated drives have none. RT path.
  virtual bool requestCalibration(int i, const drives::AmplifierCalibration& c) noexcept = 0;
  /// The calibration amplifier `i` keeps (in force, or waiting for the drives to be off).
  virtual drives::AmplifierCalibration requestedCalibration(int i) const noexcept = 0;
};

/// The simulated robot as a board's far side sees it (the nacelle_sim_robot HAL component):
/// efforts in, the actuators' true positions and velocities out. RT path: noexcept, no
/// allocation.
class SimulatedActuators {
 public:
  virtual ~SimulatedActuators() = default;
  /// One period with these efforts (N or N·m, one per amplifier); false once the simulation
  /// went wrong (it stays so).
  virtual bool step(const double* efforts) noexcept = 0;
  /// Each actuator's position (m, rad) and velocity now.
  virtual void read(double* position, double* velocity) const noexcept = 0;
};

/// A robot's configuration file, loaded and checked, and the simulated robot's start.
class RobotSetup {
 public:
  virtual ~RobotSetup() = default;
  /// control.rate (Hz), which a host's option may override (checked first).
  virtual double rate() const noexcept = 0;
  virtual void setRate(double hz) noexcept = 0;
  virtual double naturalFrequency() const noexcept = 0;  ///< the controller's (Hz)
  virtual const config::DriveSetup& hardware() const noexcept = 0;
  /// Where the simulated robot starts: `numbers` as the module's start_format says (none: the
  /// module's default start). "" if it can start there, else why not.
  virtual std::string setStart(std::span<const double> numbers) = 0;
  /// The machine on the simulated robot (started where setStart put it).
  virtual std::unique_ptr<HostedMachine> simulate(link::Segment& segment, double period) const = 0;
  /// The simulated robot alone, started where setStart put it, for a HAL that wires it to the
  /// machine's pins; null if this robot has none, or if it cannot start there.
  virtual std::unique_ptr<SimulatedActuators> simulatedActuators(double period) const = 0;
  /// The machine on a board's pins (`pins` and `calibration`: one per amplifier); null for a
  /// robot that runs on simulated drives only.
  virtual std::unique_ptr<HostedMachine> onPins(
      link::Segment& segment, std::span<const drives::AmplifierPins> pins,
      std::span<const drives::AmplifierCalibration> calibration, double period) const = 0;
};

/// One robot of Nacelle's, as registered.
struct RobotModule {
  std::string_view name;   ///< as --robot and robot= take it ("archi")
  std::string_view title;  ///< as people read it ("ARCHI")
  int amplifiers;          ///< drives or motors, at most kMaxAmplifiers
  /// Its HAL pins: nacelle.AMPLIFIER.N.{COMMAND, POSITION, ...}.
  const char* amplifier;     ///< "drive"
  const char* command_pin;   ///< "force-cmd"
  const char* position_pin;  ///< "position-fb"
  /// The simulated robot's (nacelle_sim_robot.AMPLIFIER.N.POSITION, out): "position".
  const char* simulator_position_pin;
  bool home_switch_pins;  ///< each amplifier has home-sw and index-enable (switch homing)
  /// The simulated start's numbers (nacelle-rt's --home), and the default start, for help texts.
  std::string_view start_format;   ///< "X,Y,THETA"
  std::string_view start_default;  ///< "the paper's start"
  /// Loads and checks a configuration file; throws config::ConfigError saying what is wrong.
  std::unique_ptr<RobotSetup> (*load)(const std::filesystem::path& file);
};

/// The numbers of a simulated start, as many as `format` has ("X,Y,THETA": 3), each finite and
/// nothing after them; false otherwise.
bool parseStart(const std::string& text, std::string_view format, std::vector<double>& out);

/// Adds `robot` (a module of a program built on the RT host) to the registry, before the host
/// looks robots up; a name already registered keeps its module. Not thread-safe: from main().
void registerRobotModule(const RobotModule& robot);
/// Every registered robot, in registration order.
std::span<const RobotModule* const> robotModules() noexcept;
/// The robot registered as `name`; null if none.
const RobotModule* findRobotModule(std::string_view name) noexcept;
/// The registered names joined by `separator` ("archi, dextar"), for messages.
std::string robotModuleNames(std::string_view separator);

}  // namespace nacelle::host
