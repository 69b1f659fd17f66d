// SPDX-License-Identifier: GPL-3.0-or-later
// The linear axis as the RT host runs it: its configuration, its simulated carriage, its machine.
#include "linear_axis_module.hpp"

#include "host/hosted_robot_machine.hpp"
#include "linear_axis_machine.hpp"

namespace nacelle::linear_axis {
namespace {

class LinearAxisSetup final : public host::RobotSetup {
 public:
  explicit LinearAxisSetup(LinearAxisConfig config) : config_(std::move(config)) {}

  double rate() const noexcept override { return config_.rate; }
  void setRate(double hz) noexcept override { config_.rate = hz; }
  double naturalFrequency() const noexcept override { return config_.natural_frequency; }
  const config::DriveSetup& hardware() const noexcept override { return config_.hardware; }

  std::string setStart(std::span<const double> numbers) override {
    // The simulated carriage starts at 0 m, inside the stroke the configuration checked.
    if (!numbers.empty() && numbers[0] != 0.0) return "the simulated linear axis starts at 0 m";
    return {};
  }

  std::unique_ptr<host::HostedMachine> simulate(link::Segment& segment,
                                                double period) const override {
    return std::make_unique<host::HostedRobotMachine<LinearAxisMachine, AxisInterface>>(
        config_, LinearAxisMachine::Settings{}, segment,
        std::make_unique<SimulatedAxis>(config_.plant_mass, config_.plant_friction, period));
  }

  std::unique_ptr<host::SimulatedActuators> simulatedActuators(double) const override {
    return nullptr;  // its simulation lives in its drive, beside its machine
  }

  std::unique_ptr<host::HostedMachine> onPins(link::Segment&,
                                              std::span<const drives::AmplifierPins>,
                                              std::span<const drives::AmplifierCalibration>,
                                              double) const override {
    return nullptr;  // simulated only
  }

 private:
  LinearAxisConfig config_;
};

std::unique_ptr<host::RobotSetup> load(const std::filesystem::path& file) {
  return std::make_unique<LinearAxisSetup>(loadLinearAxisConfig(file));
}

}  // namespace

const host::RobotModule kLinearAxisModule{
    .name = "linear-axis",
    .title = "linear axis",
    .amplifiers = 1,
    .amplifier = "drive",
    .command_pin = "force-cmd",
    .position_pin = "position-fb",
    .simulator_position_pin = "position",
    .home_switch_pins = false,
    .start_format = "X",
    .start_default = "0",
    .load = load,
};

}  // namespace nacelle::linear_axis
