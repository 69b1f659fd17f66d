// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 24, item 9: "no configuration may start a machine that no command can leave". Every
// config value at each end of its range, one at a time: the loader refuses it, or nacelle-rt
// refuses the start it gives the simulated robot (as app/rt/main.cpp checks it), or the
// machine it starts can be reset and enabled (in limit recovery if the start is beyond a soft
// limit) and then holds without a fault. Found by trying: a geometry that excludes the default
// start faulted for good, and 1 mm of position noise tripped the speed limit at every enable.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "config/config_error.hpp"
#include "robots/archi/archi_workspace.hpp"
#include "robots/five_bar/five_bar_kinematics.hpp"
#include "rt/machine_rig.hpp"
#include "support/fuzz_corpus.hpp"
#include "trajectory/archi_paper_move.hpp"

namespace nacelle::testing {
namespace {

struct End {
  std::string key, value;
};

/// `key`'s value in the shipped `robot` config replaced by `value`, written to a file.
std::string withValue(const std::string& robot, const End& end) {
  const std::string text = readWholeFile(config::defaultRobotConfig(robot).string());
  // "\n  key:   {value: V," where V is a number up to its comma or a list up to its "]".
  const std::size_t key = text.find("\n  " + end.key + ":");
  const std::size_t value = text.find("{value: ", key);
  EXPECT_TRUE(key != std::string::npos && value != std::string::npos &&
              text.find_first_not_of(' ', key + 4 + end.key.size()) == value)
      << end.key;
  if (key == std::string::npos || value == std::string::npos) return {};
  const std::size_t begin = value + 8;
  const std::size_t stop = text[begin] == '[' ? text.find(']', begin) + 1 : text.find(',', begin);
  const std::string changed = text.substr(0, begin) + end.value + text.substr(stop);
  const std::string file = ::testing::TempDir() + "nacelle-extremes-" + std::to_string(::getpid()) +
                           "-" + robot + ".yaml";
  std::filesystem::remove(file);
  std::ofstream(file) << changed;
  return file;
}

/// Reset, enable (or enable in limit recovery if refused at a limit), then hold 0.5 s.
template <class Rig>
void expectLeavable(Rig& rig, const std::string& what) {
  rig.run(10);
  rig.request(command(link::CommandType::kReset));
  link::Reply enable = rig.request(command(link::CommandType::kEnable));
  if (enable.status != link::ReplyStatus::kAccepted)
    enable = rig.request(command(link::CommandType::kEnableRecovery));
  EXPECT_EQ(enable.status, link::ReplyStatus::kAccepted) << what << ": " << enable.text;
  rig.run(static_cast<int>(0.5 * rig.config_.control.rate));
  const link::Status s = rig.status();
  EXPECT_EQ(s.state, link::MachineState::kEnabled) << what << ": " << s.fault;
}

const std::vector<End> kArchiEnds = {
    {"arm_length", "0.05"},
    {"arm_length", "5"},
    {"nacelle_half_width", "0.005"},
    {"nacelle_half_width", "1"},
    {"stroke", "0.01"},
    {"stroke", "10"},
    {"stroke_min", "[-10, -10, -10, -10]"},
    {"stroke_min", "[10, 10, 10, 10]"},
    {"max_speed", "0.01"},
    {"max_speed", "20"},
    {"max_force", "1"},
    {"max_force", "5e4"},
    {"carriage_mass", "0.01"},
    {"carriage_mass", "500"},
    {"nacelle_mass", "0.01"},
    {"nacelle_mass", "500"},
    {"arm_mass", "0"},
    {"arm_mass", "500"},
    {"nacelle_inertia", "1e-6"},
    {"nacelle_inertia", "100"},
    {"min_arm_angle", "1"},
    {"min_arm_angle", "79"},
    {"max_arm_angle", "11"},
    {"max_arm_angle", "89"},
    {"min_theta", "-360"},
    {"min_theta", "0"},
    {"max_theta", "360"},
    {"max_theta", "10"},
    {"viscous", "0"},
    {"viscous", "1e4"},
    {"coulomb", "0"},
    {"coulomb", "374"},
    {"natural_frequency", "5"},
    {"natural_frequency", "60"},
    {"damping_ratio", "0.5"},
    {"damping_ratio", "2"},
    {"rate", "600"},
    {"rate", "10000"},
    {"strategy_blend", "0"},
    {"strategy_blend", "2"},
    {"substeps", "1"},
    {"substeps", "100"},
    {"force_bandwidth", "1"},
    {"force_bandwidth", "1e5"},
    {"position_resolution", "0"},
    {"position_resolution", "1e-4"},
    {"position_noise", "0"},
    {"position_noise", "1e-4"},
    {"mismatch", "-0.49"},
    {"mismatch", "0.49"},
    {"drive_offsets", "[-5e-3, -5e-3, -5e-3, -5e-3]"},
    {"drive_offsets", "[5e-3, 5e-3, 5e-3, 5e-3]"},
    {"end_stop_stiffness", "1e3"},
    {"end_stop_stiffness", "1e8"},
    {"end_stop_damping", "0"},
    {"end_stop_damping", "1e6"},
};

TEST(ConfigExtremes, NoArchiConfigStartsAMachineThatNoCommandCanLeave) {
  int started = 0;
  for (const End& end : kArchiEnds) {
    const std::string what = end.key + " = " + end.value;
    config::ArchiConfig c;
    try {
      c = config::loadArchiConfig(withValue("archi", end));
    } catch (const config::ConfigError&) {
      continue;  // refused by name: nothing starts
    }
    if (!archi::ArchiWorkspace(c.model).check(trajectory::kArchiPaperStart).ok())
      continue;  // nacelle-rt refuses this start (exit 2): tested in CliFuzz
    BasicMachineRig<config::ArchiConfig, drives::SimulatedArchiDrives, machine::ArchiMachine,
                    machine::MachineSettings, archi::Pose>
        rig(c, trajectory::kArchiPaperStart);
    expectLeavable(rig, what);
    ++started;
  }
  EXPECT_GT(started, static_cast<int>(kArchiEnds.size()) / 2) << "most ends must start";
}

const std::vector<End> kDextarEnds = {
    {"base", "0.01"},
    {"base", "0.179"},
    {"link_length", "0.06"},
    {"link_length", "2"},
    {"motor_inertia", "[1e-5, 1e-5]"},
    {"motor_inertia", "[10, 10]"},
    {"coulomb", "[0, 0]"},
    {"coulomb", "[3.9, 3.9]"},
    {"platform_mass", "0.001"},
    {"platform_mass", "100"},
    {"torque_limit", "0.01"},
    {"torque_limit", "1000"},
    {"rate", "300"},
    {"rate", "10000"},
    {"natural_frequency", "2"},
    {"natural_frequency", "30"},
    {"damping_ratio", "0.5"},
    {"damping_ratio", "2"},
    {"epsilon", "0.001"},
    {"epsilon", "0.24"},
    {"alpha", "1.01"},
    {"alpha", "19"},
    {"friction_smoothing", "1e-4"},
    {"friction_smoothing", "10"},
    {"substeps", "1"},
    {"substeps", "100"},
    {"encoder_resolution", "0"},
    {"encoder_resolution", "0.01"},
    {"mismatch", "-0.49"},
    {"mismatch", "0.49"},
    {"coulomb_smoothing", "1e-4"},
    {"coulomb_smoothing", "10"},
    {"compliant_loop", "0"},
    {"compliant_loop", "1"},
    {"loop_damping_ratio", "0"},
    {"loop_damping_ratio", "1"},
};

TEST(ConfigExtremes, NoDextarConfigStartsAMachineThatNoCommandCanLeave) {
  int started = 0;
  const five_bar::Point home(0.0, 0.15);
  for (const End& end : kDextarEnds) {
    const std::string what = end.key + " = " + end.value;
    config::DextarConfig c;
    try {
      c = config::loadDextarConfig(withValue("dextar", end));
    } catch (const config::ConfigError&) {
      continue;
    }
    five_bar::Joints q;
    const five_bar::FiveBarKinematics k(c.model);
    if (!k.inverse(home, q) || k.delta(home, q) <= 0.0) continue;  // refused by nacelle-rt
    BasicMachineRig<config::DextarConfig, drives::SimulatedDextarMotors, machine::DextarMachine,
                    machine::DextarMachineSettings, five_bar::Point>
        rig(c, home);
    expectLeavable(rig, what);
    ++started;
  }
  EXPECT_GT(started, static_cast<int>(kDextarEnds.size()) / 2) << "most ends must start";
}

}  // namespace
}  // namespace nacelle::testing
