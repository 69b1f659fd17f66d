// SPDX-License-Identifier: GPL-3.0-or-later
// DexTAR as the RT floor's hosts run it: two motors, its machine, the crossing's start.
#include "host/dextar_module.hpp"

#include "config/dextar_config.hpp"
#include "drives/hal_drives.hpp"
#include "drives/simulated_dextar_motors.hpp"
#include "host/configured_robot.hpp"
#include "machine/dextar_machine.hpp"
#include "plant/five_bar_plant.hpp"
#include "robots/five_bar/five_bar_kinematics.hpp"

namespace nacelle::host {
namespace {

const five_bar::Point kCrossingStart(0.0, 0.15);

/// The five-bar's motors; their velocities from the angles, one period apart, as an encoder's.
class DextarActuators final : public SimulatedActuators {
 public:
  DextarActuators(const config::DextarConfig& config, double period)
      : plant_(config.model, config.plant, period), period_(period) {}
  bool start(const five_bar::Point& point) {
    if (!plant_.reset(point)) return false;
    previous_ = plant_.measuredAngles();
    velocity_.setZero();
    return true;
  }
  bool step(const double* efforts) noexcept override {
    const bool healthy = plant_.step(five_bar::Joints(efforts[0], efforts[1]));
    const five_bar::Joints q = plant_.measuredAngles();
    velocity_ = (q - previous_) / period_;
    previous_ = q;
    return healthy;
  }
  void read(double* position, double* velocity) const noexcept override {
    for (int i = 0; i < 2; ++i) {
      position[i] = previous_[i];
      velocity[i] = velocity_[i];
    }
  }

 private:
  plant::FiveBarPlant plant_;
  double period_;
  five_bar::Joints previous_ = five_bar::Joints::Zero(), velocity_ = five_bar::Joints::Zero();
};

class DextarSetup final : public ConfiguredRobot<config::DextarConfig, five_bar::Point> {
 public:
  explicit DextarSetup(config::DextarConfig config)
      : ConfiguredRobot(std::move(config), kCrossingStart) {}

  std::string setStart(std::span<const double> numbers) override {
    start_ = numbers.size() == 2 ? five_bar::Point(numbers[0], numbers[1]) : kCrossingStart;
    five_bar::Joints q;
    const five_bar::FiveBarKinematics k(config_.model);
    if (!k.inverse(start_, q))
      return "(" + std::to_string(start_.x()) + ", " + std::to_string(start_.y()) +
             ") m is out of DexTAR's reach";
    if (k.delta(start_, q) <= 0.0)
      return "the robot starts in assembly mode +1, above the singular curve";
    return {};
  }

  std::unique_ptr<HostedMachine> simulate(link::Segment& segment, double period) const override {
    return std::make_unique<HostedRobotMachine<machine::DextarMachine, drives::MotorInterface>>(
        config_, machine::DextarMachineSettings{}, segment,
        std::make_unique<drives::SimulatedDextarMotors>(config_.model, config_.plant, period,
                                                        start_, config_.simulated_homing));
  }

  std::unique_ptr<SimulatedActuators> simulatedActuators(double period) const override {
    return actuatorsAtStart<DextarActuators>(period);
  }

  std::unique_ptr<HostedMachine> onPins(link::Segment& segment,
                                        std::span<const drives::AmplifierPins> pins,
                                        std::span<const drives::AmplifierCalibration> calibration,
                                        double period) const override {
    return machineOnPins<machine::DextarMachine, drives::PinDextarMotors, 2>(
        segment, pins, calibration, period, machine::DextarMachineSettings{});
  }
};

std::unique_ptr<RobotSetup> loadDextar(const std::filesystem::path& file) {
  return std::make_unique<DextarSetup>(config::loadDextarConfig(file));
}

}  // namespace

const RobotModule kDextarModule{
    .name = "dextar",
    .title = "DexTAR",
    .amplifiers = 2,
    .amplifier = "motor",
    .command_pin = "torque-cmd",
    .position_pin = "angle-fb",
    .simulator_position_pin = "angle",
    .home_switch_pins = true,
    .start_format = "X,Y",
    .start_default = "the crossing's start 0,0.15",
    .load = loadDextar,
};

}  // namespace nacelle::host
