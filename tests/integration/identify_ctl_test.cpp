// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-ctl identify against a real nacelle-rt whose simulated robot has a truth of its own,
// per drive (ARCHI) and per motor (DexTAR): the excitation and the validation run designed,
// checked and run by the machine, recorded from its telemetry, and the parameters of that
// truth recovered; the refusals (disabled, another config than the machine's, bad options)
// said, and nothing written then.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "integration/ctl_run.hpp"
#include "integration/rt_process.hpp"
#include "support/plant_truth_config.hpp"

namespace nacelle::testing {
namespace {

/// The shipped `robot` config with `text` inserted after its `simulation:` line, in TempDir.
std::string configWithPlant(const std::string& robot, const std::string& name,
                            const std::string& text) {
  const std::string file = ::testing::TempDir() + name + ".yaml";
  EXPECT_TRUE(writeConfigWithPlant(NACELLE_SOURCE_DIR, robot, text, file))
      << "no simulation: section in the shipped config";
  return file;
}

nlohmann::json report(const std::filesystem::path& dir) {
  std::ifstream file(dir / "report.json");
  return nlohmann::json::parse(file);
}

/// Rows of a recording (its header aside).
int rows(const std::filesystem::path& csv) {
  std::ifstream file(csv);
  int n = -1;
  for (std::string line; std::getline(file, line);) ++n;
  return n;
}

// ARCHI's whole run through a machine is HalMachine.IdentifiesArchiThroughArchiSimHal's (the
// same client against nacelle-hal); here what is refused before anything moves.
TEST(IdentifyCtl, WhatCannotRunIsRefusedBeforeAnythingMovesOrIsWritten) {
  const std::string name = uniqueName("identify");
  RtProcess rt(name);
  ASSERT_TRUE(rt.ready()) << rt.log();
  const std::filesystem::path dir = ::testing::TempDir() + name + "-out";
  std::string err;
  // Disabled: refused before anything is designed or written.
  EXPECT_EQ(ctl({"--name", name, "identify", "--out", dir.string()}, &err), 1);
  EXPECT_NE(err.find("enable it first"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir / "report.json"));
  EXPECT_EQ(ctl({"--name", name, "identify", "--out", dir.string(), "--periods", "0.5"}, &err), 2);
  EXPECT_EQ(ctl({"--name", name, "identify", "--out", dir.string(), "--periods", "101"}, &err), 2);
  EXPECT_EQ(ctl({"--name", name, "identify", "--out", dir.string(), "--approach-speed", "0"}, &err),
            2);
  ASSERT_EQ(ctl({"--name", name, "enable"}, &err), 0) << err;
  // Another config than the machine's: its force limit tells.
  std::string other = readFile(std::string(NACELLE_SOURCE_DIR) + "/resources/robots/archi.yaml");
  const std::string limit = "max_force: {value: 750";
  ASSERT_NE(other.find(limit), std::string::npos);
  other.replace(other.find(limit), limit.size(), "max_force: {value: 700");
  const std::string other_file = ::testing::TempDir() + name + "-other.yaml";
  std::ofstream(other_file) << other;
  EXPECT_EQ(ctl({"--name", name, "identify", "--config", other_file, "--out", dir.string()}, &err),
            2);
  EXPECT_NE(err.find("not the config this nacelle-rt runs"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir / "report.json"));
  EXPECT_EQ(link::LinkMonitor(name).status().state, link::MachineState::kEnabled)
      << "nothing moved";
  std::filesystem::remove(other_file);
}

TEST(IdentifyCtl, DextarsMotorsComeOutOfTheirOwnTruthThroughARunningMachine) {
  const std::string name = uniqueName("identify-dextar");
  const std::string config = configWithPlant(
      "dextar", name,
      "  plant:\n"
      "    motor_inertia: {value: [0.0128, 0.0157], unit: kg*m^2, source: assumed}\n"
      "    coulomb:       {value: [0.36, 0.31], unit: N*m, source: assumed}\n"
      "    platform_mass: {value: 0.47, unit: kg, source: assumed}\n");
  RtProcess rt(name, {"--robot", "dextar", "--config", config});
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err, out;
  ASSERT_EQ(ctl({"--name", name, "enable"}, &err), 0) << err;
  const std::filesystem::path dir = ::testing::TempDir() + name + "-out";
  // Two periods of 0.8 s are too short a recording: said before anything moves.
  EXPECT_EQ(ctl({"--name", name, "identify", "--config", config, "--out", dir.string(),
                 "--validation-periods", "2"},
                &err),
            3);
  EXPECT_NE(err.find("would last 1.6 s"), std::string::npos) << err;
  ASSERT_EQ(ctl({"--name", name, "identify", "--config", config, "--out", dir.string(), "--periods",
                 "4", "--validation-periods", "3", "--approach-speed", "0.1"},
                &err, &out),
            0)
      << err << out;
  const nlohmann::json r = report(dir);
  EXPECT_LE(r["validation"]["rms_error_percent"].get<double>(), 10.0);
  const auto& p = r["parameters"];
  const auto near = [&](const std::string& key, int i, double truth) {
    const auto& v =
        i < 0 ? p[key]["identified"] : p[key]["identified"][static_cast<std::size_t>(i)];
    EXPECT_NEAR(v.get<double>(), truth, 0.02 * truth) << key << " " << i;
  };
  near("model.motor_inertia", 0, 0.0128);
  near("model.motor_inertia", 1, 0.0157);
  near("model.coulomb", 0, 0.36);
  near("model.coulomb", 1, 0.31);
  near("model.platform_mass", -1, 0.47);
  EXPECT_NEAR(rows(dir / "excitation.csv"), 4000, 2) << "four periods of 1 s at 1 kHz";
  // The machine's recordings solve offline to the same parameters (nacelle-sim identify solve).
  const std::string solve = std::string(NACELLE_SIM_PATH) + " identify solve --robot dextar" +
                            " --config '" + config + "' --excitation-run '" +
                            (dir / "excitation.csv").string() + "' --validation-run '" +
                            (dir / "validation.csv").string() + "' --out '" +
                            (dir / "offline").string() + "' > /dev/null 2>&1";
  ASSERT_EQ(std::system(solve.c_str()), 0) << solve;
  const nlohmann::json offline = report(dir / "offline");
  // Every digit is in the CSV; the period comes from the config there, from the machine here.
  EXPECT_NEAR(offline["parameters"]["model.platform_mass"]["identified"].get<double>(),
              p["model.platform_mass"]["identified"].get<double>(), 1e-9);
  const config::DextarConfig identified = config::loadDextarConfig(dir / "identified.yaml");
  EXPECT_NEAR(identified.control.motor_inertia[1], 0.0157, 0.02 * 0.0157);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(config);
}

}  // namespace
}  // namespace nacelle::testing
