// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-ctl calibrate against a real nacelle-rt whose simulated drives read with offsets: the
// robot moved through the designed poses, the offsets found from the fourth encoder in the
// zero-mean gauge, and the refusals (disabled, DexTAR, bad options) said.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "integration/ctl_run.hpp"
#include "integration/rt_process.hpp"

namespace nacelle::testing {
namespace {

/// The shipped ARCHI config, its simulated drives reading with `offsets` (m, as YAML).
std::string configWithOffsets(const std::string& name, const std::string& offsets) {
  std::string text = readFile(std::string(NACELLE_SOURCE_DIR) + "/resources/robots/archi.yaml");
  const std::string from = "[20.0e-6, -10.0e-6, 15.0e-6, -5.0e-6]";
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "simulation.drive_offsets moved in the shipped config";
  text.replace(at, from.size(), offsets);
  const std::string file = ::testing::TempDir() + name + ".yaml";
  std::ofstream(file) << text;
  return file;
}

TEST(CalibrateCtl, FindsTheDriveOffsetsThroughARunningMachine) {
  const std::string name = uniqueName("calibrate");
  // Within what the enable check lets a robot enable with (a 2 mm loop-closure residual).
  const std::string config = configWithOffsets(name, "[1.0e-3, -1.0e-3, 0.5e-3, 0.8e-3]");
  RtProcess rt(name, {"--config", config});
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err, out;
  // Disabled: refused, nothing moves.
  EXPECT_EQ(ctl({"--name", name, "calibrate", "--config", config, "--poses", "6"}, &err), 1);
  EXPECT_NE(err.find("enable it first"), std::string::npos) << err;
  EXPECT_EQ(ctl({"--name", name, "calibrate", "--poses", "1"}, &err), 2);
  ASSERT_EQ(ctl({"--name", name, "enable"}, &err), 0) << err;
  // Six poses, quickly: enough for the three observable combinations and a noise estimate.
  ASSERT_EQ(ctl({"--name", name, "--json", "calibrate", "--config", config, "--poses", "6",
                 "--speed", "0.4"},
                &err, &out),
            0)
      << err << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_TRUE(j["solved"].get<bool>());
  EXPECT_EQ(j["gauge"], "zero_mean");
  EXPECT_EQ(j["observable_rank"], 3);
  // The truth less its mean (0.325 mm): what the readings can tell.
  const double truth[4] = {0.675e-3, -1.325e-3, 0.175e-3, 0.475e-3};
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(j["offsets"][i].get<double>(), truth[i], 20e-6) << "drive " << i + 1;
  EXPECT_GT(j["rms_before"].get<double>(), 100e-6) << "the offsets were there to find";
  EXPECT_LT(j["rms_after"].get<double>(), 5e-6);
  std::filesystem::remove(config);
}

}  // namespace
}  // namespace nacelle::testing
