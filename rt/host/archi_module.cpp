// SPDX-License-Identifier: GPL-3.0-or-later
// ARCHI as the RT floor's hosts run it: four linear drives, its machine, the paper's start.
#include "host/archi_module.hpp"

#include "config/archi_config.hpp"
#include "drives/hal_drives.hpp"
#include "drives/simulated_archi_drives.hpp"
#include "host/configured_robot.hpp"
#include "machine/archi_machine.hpp"
#include "plant/archi_plant.hpp"
#include "robots/archi/archi_workspace.hpp"
#include "trajectory/archi_paper_move.hpp"

namespace nacelle::host {
namespace {

class ArchiActuators final : public SimulatedActuators {
 public:
  ArchiActuators(const config::ArchiConfig& config, double period)
      : plant_(config.model, config.plant, period) {}
  bool start(const archi::Pose& pose) { return plant_.reset(pose); }
  bool step(const double* efforts) noexcept override {
    return plant_.step(archi::DriveVector(efforts[0], efforts[1], efforts[2], efforts[3]));
  }
  void read(double* position, double* velocity) const noexcept override {
    const plant::DriveFeedback f = plant_.feedback();
    for (int i = 0; i < 4; ++i) {
      position[i] = f.position[i];
      velocity[i] = f.velocity[i];
    }
  }

 private:
  plant::ArchiPlant plant_;
};

class ArchiSetup final : public ConfiguredRobot<config::ArchiConfig, archi::Pose> {
 public:
  explicit ArchiSetup(config::ArchiConfig config)
      : ConfiguredRobot(std::move(config), trajectory::kArchiPaperStart) {}

  std::string setStart(std::span<const double> numbers) override {
    start_ = numbers.size() == 3 ? archi::Pose(numbers[0], numbers[1], numbers[2])
                                 : trajectory::kArchiPaperStart;
    // The default start too: with another geometry the simulated robot would start where no
    // pose explains its drives, a fault that neither reset nor enable ever clears.
    const archi::PoseVerdict verdict = archi::ArchiWorkspace(config_.model).check(start_);
    return verdict.ok() ? std::string() : archi::describe(verdict);
  }

  std::unique_ptr<HostedMachine> simulate(link::Segment& segment, double period) const override {
    return std::make_unique<HostedRobotMachine<machine::ArchiMachine, drives::DriveInterface>>(
        config_, machine::MachineSettings{}, segment,
        std::make_unique<drives::SimulatedArchiDrives>(config_.model, config_.plant, period,
                                                       start_));
  }

  std::unique_ptr<SimulatedActuators> simulatedActuators(double period) const override {
    return actuatorsAtStart<ArchiActuators>(period);
  }

  std::unique_ptr<HostedMachine> onPins(link::Segment& segment,
                                        std::span<const drives::AmplifierPins> pins,
                                        std::span<const drives::AmplifierCalibration> calibration,
                                        double period) const override {
    return machineOnPins<machine::ArchiMachine, drives::PinArchiDrives, 4>(
        segment, pins, calibration, period, machine::MachineSettings{});
  }
};

std::unique_ptr<RobotSetup> loadArchi(const std::filesystem::path& file) {
  return std::make_unique<ArchiSetup>(config::loadArchiConfig(file));
}

}  // namespace

const RobotModule kArchiModule{
    .name = "archi",
    .title = "ARCHI",
    .amplifiers = 4,
    .amplifier = "drive",
    .command_pin = "force-cmd",
    .position_pin = "position-fb",
    .simulator_position_pin = "position",
    .home_switch_pins = false,
    .start_format = "X,Y,THETA",
    .start_default = "the paper's start",
    .load = loadArchi,
};

}  // namespace nacelle::host
