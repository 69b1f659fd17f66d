// SPDX-License-Identifier: GPL-3.0-or-later
// Trajectory programs through nacelle-ctl against a real nacelle-rt: the preview from the
// robot's own pose, a program run to its end, one refused before anything moves, and one
// cut short by an e-stop that runs none of its remaining steps.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "integration/ctl_run.hpp"
#include "integration/rt_process.hpp"

namespace nacelle::testing {
namespace {

using namespace std::chrono_literals;

const std::string kExample =
    std::string(NACELLE_SOURCE_DIR) + "/resources/programs/archi-pick-and-back.yaml";

std::string writeProgram(const std::string& name, const std::string& steps) {
  const std::string file = ::testing::TempDir() + name + "-" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(file) << "format: nacelle-program\nversion: 1\nrobot: archi\nsteps:\n" << steps;
  return file;
}

TEST(ProgramCtl, CheckPreviewsFromTheRobotsPoseWithoutASlotOrMotion) {
  RtProcess rt(uniqueName("prog-check"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err, out;
  ASSERT_EQ(ctl({"--name", rt.name(), "--json", "program", "check", kExample}, &err, &out), 0)
      << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_EQ(j["robot"], "archi");
  // From where the robot is: the paper's start, its home.
  EXPECT_NEAR(j["steps"][0]["from"][0].get<double>(), 0.95, 1e-3);
  EXPECT_GT(j["total"]["predicted"]["min-2"]["peak_force"].get<double>(), 10.0);
  link::LinkMonitor monitor(rt.name());
  EXPECT_EQ(monitor.status().state, link::MachineState::kDisabled) << "nothing enabled or moved";
}

TEST(ProgramCtl, RunGoesToTheEndAndLeavesTheRobotAtTheLastGoal) {
  RtProcess rt(uniqueName("prog-run"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err, out;
  ASSERT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
  const std::string file = writeProgram("run",
                                        "  - move: {pose: [1.2, -0.6, 0.3], duration: 0.5}\n"
                                        "  - dwell: 0.2\n"
                                        "  - strategy: {name: min-inf}\n"
                                        "  - move: {pose: [1.1, -0.55, 0.5], duration: 0.4}\n");
  ASSERT_EQ(ctl({"--name", rt.name(), "--json", "program", "run", file}, &err, &out), 0) << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["result"], "done");
  EXPECT_EQ(j["steps_done"].get<int>(), 4);
  EXPECT_GT(j["seconds"].get<double>(), 1.1) << "0.5 + 0.2 + 0.4 s of steps";
  // Each move's measured peak, from the telemetry, beside the preview's for its strategy.
  ASSERT_EQ(j["measured"].size(), 2u) << "the two moves";
  for (const auto& m : j["measured"]) {
    EXPECT_EQ(m["kind"], "move");
    EXPECT_EQ(m["unit"], "N");
    EXPECT_TRUE(m["complete"].get<bool>());
    const double predicted = m["predicted_peak"].get<double>();
    EXPECT_GT(predicted, 5.0);
    EXPECT_NEAR(m["peak"].get<double>(), predicted, 0.15 * predicted + 5.0) << m.dump();
  }
  const link::LinkMonitor monitor(rt.name());
  const link::Status s = monitor.status();
  EXPECT_NEAR(s.pose[0], 1.1, 1e-3);
  EXPECT_NEAR(s.pose[2], 0.5, 1e-3);
  EXPECT_EQ(monitor.latestValue("strategy"), 2.0) << "the strategy step reached nacelle-rt";
  EXPECT_EQ(s.state, link::MachineState::kEnabled);
}

TEST(ProgramCtl, ARefusedProgramMovesNothing) {
  RtProcess rt(uniqueName("prog-refused"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err;
  ASSERT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
  const std::string file = writeProgram("refused",
                                        "  - move: {pose: [1.2, -0.6, 0.3], duration: 0.8}\n"
                                        "  - dwell: 0.2\n"
                                        "  - move: {pose: [2.5, -0.6, 0.0], duration: 0.8}\n");
  EXPECT_EQ(ctl({"--name", rt.name(), "program", "run", file}, &err), 1);
  EXPECT_NE(err.find("refused before it ran: step 3 (move)"), std::string::npos) << err;
  const link::Status s = link::LinkMonitor(rt.name()).status();
  EXPECT_EQ(s.motions_completed, 0u) << "not even the first step ran";
  EXPECT_NEAR(s.pose[0], 0.95, 1e-3);
  const std::string dextar = ::testing::TempDir() + "dextar-prog.yaml";
  std::ofstream(dextar) << "format: nacelle-program\nversion: 1\nrobot: dextar\nsteps:\n"
                           "  - crossing: {}\n";
  EXPECT_EQ(ctl({"--name", rt.name(), "program", "run", dextar}, &err), 2);
  EXPECT_NE(err.find("a program for dextar, not for archi"), std::string::npos) << err;
}

TEST(ProgramCtl, AnEstopEndsTheProgramAndNoLaterStepRuns) {
  RtProcess rt(uniqueName("prog-estop"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err;
  ASSERT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
  const std::string file = writeProgram("estop",
                                        "  - move: {pose: [1.2, -0.6, 0.3], duration: 0.6}\n"
                                        "  - dwell: 2.0\n"
                                        "  - move: {pose: [1.1, -0.55, 0.5], duration: 0.4}\n");
  const std::string log = ::testing::TempDir() + rt.name() + "-program.log";
  const pid_t program = spawn(NACELLE_CTL_PATH, {"--name", rt.name(), "program", "run", file}, log);
  std::this_thread::sleep_for(1200ms);  // into the dwell
  ASSERT_EQ(ctl({"--name", rt.name(), "estop"}, &err), 0) << err;
  int status = 0;
  ASSERT_EQ(::waitpid(program, &status, 0), program);
  EXPECT_EQ(WEXITSTATUS(status), 1) << readFile(log);
  EXPECT_NE(readFile(log).find("after 1 of 3 steps: step 2 (dwell): the robot left hold"),
            std::string::npos)
      << readFile(log);
  const link::Status s = link::LinkMonitor(rt.name()).status();
  EXPECT_EQ(s.state, link::MachineState::kEstop);
  EXPECT_NEAR(s.pose[0], 1.2, 2e-3) << "the third step never ran";
}

TEST(ProgramCtl, ADextarProgramCrossesTheSingularityAndComesBack) {
  RtProcess rt(uniqueName("prog-dextar"), {"--robot", "dextar"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err, out;
  const std::string example =
      std::string(NACELLE_SOURCE_DIR) + "/resources/programs/dextar-cross-and-back.yaml";
  ASSERT_EQ(ctl({"--name", rt.name(), "--json", "program", "check", example}, &err, &out), 0)
      << err;
  EXPECT_TRUE(nlohmann::json::parse(out)["ok"].get<bool>());
  ASSERT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
  ASSERT_EQ(ctl({"--name", rt.name(), "--json", "program", "run", example}, &err, &out), 0) << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["steps_done"].get<int>(), 5);
  // Moves and the crossing measured in N*m; the crossing's peak is the largest.
  ASSERT_EQ(j["measured"].size(), 4u) << "3 moves and the crossing";
  EXPECT_EQ(j["measured"][1]["kind"], "crossing");
  EXPECT_EQ(j["measured"][1]["unit"], "N*m");
  EXPECT_GT(j["measured"][1]["peak"].get<double>(), 5.0);
  EXPECT_GT(j["measured"][1]["predicted_peak"].get<double>(), 5.0);
  const link::LinkMonitor monitor(rt.name());
  const link::Status s = monitor.status();
  EXPECT_EQ(monitor.latestValue("assembly_mode"), 1.0) << "crossed twice: back in mode +1";
  EXPECT_NEAR(s.pose[1], 0.15, 1e-3);
  EXPECT_EQ(s.last_motion_result, 1u) << s.fault;
}

}  // namespace
}  // namespace nacelle::testing
