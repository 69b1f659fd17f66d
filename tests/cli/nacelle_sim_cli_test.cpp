// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-sim run as a user runs it: JSON shapes, agreement with the library, bad input.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

namespace {

struct SimRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

SimRun runSim(const std::string& args) {
  // ctest runs the cases of this file in parallel processes: one stderr file each.
  const std::string err_file =
      ::testing::TempDir() + "nacelle-sim-stderr-" + std::to_string(::getpid()) + ".txt";
  const std::string command = std::string(NACELLE_SIM_PATH) + " " + args + " 2>" + err_file;
  SimRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  std::array<char, 4096> buffer;
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (FILE* f = std::fopen(err_file.c_str(), "r")) {
    while ((n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0)
      run.err.append(buffer.data(), n);
    std::fclose(f);
  }
  return run;
}

TEST(NacelleSimCli, KinematicsJson) {
  const SimRun r = runSim("kinematics --robot archi --pose 0.95,-0.5,1.5707963267948966 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["q"].size(), 4u);
  ASSERT_EQ(j["jm"].size(), 4u);
  ASSERT_EQ(j["jm"][0].size(), 3u);
  const double s1 = std::sqrt(0.88 * 0.88 - 0.555 * 0.555);
  EXPECT_NEAR(j["q"][0].get<double>(), 0.95 - s1, 1e-12);
  EXPECT_NEAR(j["jm"][0][0].get<double>(), 1.0, 1e-15);
}

TEST(NacelleSimCli, DistributeJsonHasEveryStrategy) {
  const SimRun r =
      runSim("distribute --robot archi --pose 1.1,-0.6,0.3 --wrench 50,-120,5 --preload 20 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["null_space"].size(), 4u);
  double min2 = 0, min_inf = 0;
  for (const char* name : {"two-arm", "min-2", "min-inf"}) {
    const auto& s = j["strategies"][name];
    ASSERT_EQ(s["forces"].size(), 4u) << name;
    for (const char* key : {"max_abs", "norm2", "lambda", "residual"})
      EXPECT_TRUE(s[key].is_number()) << name << "." << key;
    EXPECT_LT(s["residual"].get<double>(), 1e-9);
  }
  min2 = j["strategies"]["min-2"]["max_abs"].get<double>();
  min_inf = j["strategies"]["min-inf"]["max_abs"].get<double>();
  EXPECT_LE(min_inf, min2);
  EXPECT_NEAR(j["strategies"]["min-2"]["lambda"].get<double>(), 0.0, 1e-9);
}

TEST(NacelleSimCli, ForwardJsonRoundTrip) {
  const SimRun k = runSim("kinematics --pose 1.2,-0.6,0.4 --json");
  ASSERT_EQ(k.exit_code, 0) << k.err;
  const auto q = nlohmann::json::parse(k.out)["q"];
  char args[256];
  std::snprintf(args, sizeof args, "forward --q %.17g,%.17g,%.17g,%.17g --json", q[0].get<double>(),
                q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
  const SimRun f = runSim(args);
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const auto j = nlohmann::json::parse(f.out);
  EXPECT_EQ(j["status"], "converged");
  EXPECT_NEAR(j["pose"][0].get<double>(), 1.2, 1e-9);
  EXPECT_NEAR(j["pose"][2].get<double>(), 0.4, 1e-9);
  EXPECT_EQ(j["subsets"].size(), 4u);
  EXPECT_EQ(j["valid"], true);
}

TEST(NacelleSimCli, ArchiPaperJsonHasEveryStrategyAndTheGoals) {
  const SimRun r = runSim("run archi-paper --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["realtime_factor"].get<double>(), 1.0);
  for (const char* name : {"two-arm", "min-2", "min-inf"}) {
    const auto& s = j["strategies"][name];
    for (const char* key :
         {"peak_force", "rms_force", "max_error_xy_mm", "max_error_theta_deg", "peak_speed",
          "peak_accel_g", "peak_drive_speed", "peak_null_projection"})
      EXPECT_TRUE(s[key].is_number()) << name << "." << key;
    EXPECT_EQ(s["peak_force_per_drive"].size(), 4u);
    EXPECT_LT(s["max_error_xy_mm"].get<double>(), 2.5);
  }
  EXPECT_LT(j["strategies"]["min-inf"]["peak_force"].get<double>(),
            j["strategies"]["min-2"]["peak_force"].get<double>());
  // min-2 applies no null-space force; the others do.
  EXPECT_LT(j["strategies"]["min-2"]["peak_null_projection"].get<double>(), 1e-6);
  EXPECT_GT(j["strategies"]["min-inf"]["peak_null_projection"].get<double>(), 1.0);
}

TEST(NacelleSimCli, CsvHasAHeaderAndEveryCycle) {
  const std::string dir = ::testing::TempDir() + "nacelle-csv-test";
  const SimRun r = runSim(
      "run move --from 1.0,-0.5,0 --to 1.1,-0.55,0.5 --duration 0.5 "
      "--strategy min-inf --json --csv " +
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  FILE* f = std::fopen((dir + "/min-inf.csv").c_str(), "r");
  ASSERT_NE(f, nullptr);
  int lines = 0;
  char line[8192];
  std::string header;
  while (std::fgets(line, sizeof line, f)) {
    if (lines == 0) header = line;
    ++lines;
  }
  std::fclose(f);
  EXPECT_EQ(header.rfind("time,x_d,y_d,theta_d,", 0), 0u) << header;
  EXPECT_NE(header.find("F1_min-inf"), std::string::npos);
  EXPECT_EQ(lines, 1 + 1200);  // (0.5 s move + 0.1 s settle) at 2 kHz
  EXPECT_FALSE(std::fopen((dir + "/two-arm.csv").c_str(), "r")) << "only the strategy asked for";
}

TEST(NacelleSimCli, PlotsAreWrittenAsPngOffscreen) {
  const std::string dir = ::testing::TempDir() + "nacelle-plots-test";
  const SimRun r = runSim("run archi-paper --plots " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  for (const char* name :
       {"two-arm-forces.png", "min-2-forces.png", "min-inf-forces.png",
        "min-inf-null-projection.png", "min-2-errors.png", "velocities.png", "accelerations.png"}) {
    FILE* f = std::fopen((dir + "/" + name).c_str(), "rb");
    ASSERT_NE(f, nullptr) << name;
    unsigned char magic[8] = {};
    EXPECT_EQ(std::fread(magic, 1, 8, f), 8u);
    std::fseek(f, 0, SEEK_END);
    EXPECT_GT(std::ftell(f), 10000) << name << " looks empty";
    std::fclose(f);
    EXPECT_EQ(magic[1], 'P');
    EXPECT_EQ(magic[2], 'N');
    EXPECT_EQ(magic[3], 'G');
  }
}

TEST(NacelleSimCli, InfeasibleMoveRefusedWithTheLimitAndNoOutput) {
  const std::string dir = ::testing::TempDir() + "nacelle-refused-test";
  const SimRun r =
      runSim("run move --from 0.95,-0.5,1.5708 --to 1.35,-0.65,0 --duration 0.3 --csv " + dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("move refused"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("limit 2.500 m/s"), std::string::npos) << r.err;
  EXPECT_FALSE(std::fopen((dir + "/min-2.csv").c_str(), "r"));
}

TEST(NacelleSimCli, RunMoveWithItsDefaultsIsThePapersMoveToTheNewton) {
  // --accel-fraction's default is exactly the paper's third, as the study and run archi-paper
  // use it, not the 0.333333 CLI11 would print and parse back.
  const SimRun paper = runSim("run archi-paper --json");
  const SimRun move = runSim(
      "run move --from 0.95,-0.5,1.5707963267948966 --to 1.35,-0.65,0 --duration 0.4 --json");
  ASSERT_EQ(paper.exit_code, 0) << paper.err;
  ASSERT_EQ(move.exit_code, 0) << move.err;
  const auto a = nlohmann::json::parse(paper.out), b = nlohmann::json::parse(move.out);
  ASSERT_TRUE(a.contains("strategies")) << paper.out.substr(0, 300);
  for (const char* strategy : {"two-arm", "min-2", "min-inf"}) {
    const double pa = a["strategies"][strategy]["peak_force"].get<double>();
    const double pb = b["strategies"][strategy]["peak_force"].get<double>();
    EXPECT_NEAR(pb, pa, 1e-9 * pa) << strategy;
  }
}

TEST(NacelleSimCli, AccelPhaseShorterThanAControlPeriodIsRefusedAtTheInput) {
  // Issue 39 item 8: 1/1000 of 0.4 s is 0.4 ms, under a 2 kHz cycle; it ran with 1 173 N
  // drive forces, and every fraction down to 5e-324 ran.
  struct Case {
    const char* fraction;
    const char* phase;
  };
  for (const Case c : {Case{"0.001", "would last 0.4 ms"}, Case{"5e-324", "would last"}}) {
    const SimRun r =
        runSim(std::string("run move --from 0.95,-0.5,1.5708 --to 1.15,-0.6,0.1 --duration 0.4 "
                           "--accel-fraction ") +
               c.fraction);
    EXPECT_EQ(r.exit_code, 2) << c.fraction;
    EXPECT_TRUE(r.out.empty()) << c.fraction << ": " << r.out;
    EXPECT_NE(r.err.find(std::string("--accel-fraction: the acceleration phase ") + c.phase),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("shorter than a control period (0.5 ms)"), std::string::npos) << r.err;
  }
}

TEST(NacelleSimCli, CalibrateRecoversInjectedOffsetsInTheStatedGauge) {
  // Offsets of up to 5 mm in the plant, 3 µm of encoder noise: the issue's bound is 0.5 mm.
  const SimRun r = runSim(
      "calibrate --offsets 0.005,-0.005,0.002,0.004 --noise 3e-6 --reference-drive 2 "
      "--json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["gauge"], "relative_to_drive");
  ASSERT_EQ(j["offsets"].size(), 4u);
  // Relative to drive 2 (its offset 0 by the gauge): the truth is o - o2.
  const double truth[4] = {0.010, 0.0, 0.007, 0.009};
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(j["offsets"][i].get<double>(), truth[i], 0.5e-3) << "drive " << i + 1;
  EXPECT_LT(j["rms_after"].get<double>(), 1e-5);
  EXPECT_GT(j["rms_before"].get<double>(), 1e-3) << "the offsets were there to find";
  EXPECT_EQ(j["observable_rank"], 3) << "the common offset is never observable";
  ASSERT_EQ(j["unobservable"].size(), 1u);
}

TEST(NacelleSimCli, CalibrateRefusesBadInputAndTooFewPoses) {
  const SimRun beyond = runSim("calibrate --offsets 0.2,0,0,0");
  EXPECT_EQ(beyond.exit_code, 2);
  EXPECT_NE(beyond.err.find("beyond ±0.005 m"), std::string::npos) << beyond.err;
  const SimRun nan = runSim("calibrate --offsets 0.001,nan,0,0");
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_NE(nan.err.find("not a finite number"), std::string::npos) << nan.err;
  const SimRun few = runSim("calibrate --poses 3 --json");
  EXPECT_EQ(few.exit_code, 3) << "cannot calibrate: " << few.out;
  EXPECT_EQ(nlohmann::json::parse(few.out)["status"], "too_few_readings");
}

TEST(NacelleSimCli, DextarCrossingJsonHasTheIssuesKeys) {
  const SimRun r = runSim("run dextar-crossing --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"crossed", "assembly_mode_changes", "max_joint_error_deg", "final_joint_error_deg",
        "saturated_ms", "max_abs_torque", "min_abs_delta", "min_line_distance_mm",
        "min_line_distance_estimate_mm", "mode_tracking_matched", "longest_mode_mismatch_ms",
        "max_chain_compression", "max_estimate_error_mm"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["crossed"].get<bool>());
  EXPECT_EQ(j["assembly_mode_changes"].get<int>(), 2);
  EXPECT_LT(j["max_joint_error_deg"].get<double>(), 2.0);
  // The shipped configuration runs the compliant loop; the JSON says which and how stiff.
  EXPECT_TRUE(j["loop"]["compliant"].get<bool>());
  EXPECT_NEAR(j["loop"]["stiffness"].get<double>(), 9.27e5, 0.01e5);
  EXPECT_EQ(j["loop"]["tracker"], "coasting");
  const SimRun rigid = runSim("run dextar-crossing --loop rigid --json");
  const SimRun with_eta = runSim("run dextar-crossing --loop rigid --eta -2,2 --json");
  ASSERT_EQ(rigid.exit_code, 0) << rigid.err;
  ASSERT_EQ(with_eta.exit_code, 0) << with_eta.err;
  const auto rj = nlohmann::json::parse(rigid.out);
  const auto k = nlohmann::json::parse(with_eta.out);
  EXPECT_FALSE(rj["loop"]["compliant"].get<bool>());
  EXPECT_TRUE(rj["loop"]["stiffness"].is_null());
  EXPECT_EQ(k["eta"][0].get<double>(), -2.0);
  EXPECT_GT(k["max_abs_torque"].get<double>(), rj["max_abs_torque"].get<double>());
  EXPECT_EQ(rj["max_chain_compression"].get<double>(), 0.0);
}

TEST(NacelleSimCli, DextarStiffnessMapRowsAreTheScales) {
  const std::string dir = ::testing::TempDir() + "nacelle-stiffness-map-test";
  const SimRun r = runSim(
      "run dextar-stiffness-map --scales 0.3,3 --magnitudes 0,2 --json "
      "--csv " +
      dir + " --plots " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 4u);  // 2 scales × 2 signs
  for (const auto& row : j["rows"]) {
    const double scale = row["stiffness_scale"].get<double>();
    EXPECT_TRUE(scale == 0.3 || scale == 3.0) << scale;
    EXPECT_NEAR(row["loop_stiffness"].get<double>(), scale * 9.27e5, scale * 0.01e5);
    EXPECT_DOUBLE_EQ(row["duration"].get<double>(), 0.8);
    for (const auto& cell : row["cells"]) EXPECT_TRUE(cell["crossed"].get<bool>());
  }
  for (const char* file : {"/dextar-stiffness-map.png", "/dextar-stiffness-map.csv"}) {
    FILE* f = std::fopen((dir + file).c_str(), "rb");
    EXPECT_NE(f, nullptr) << file;
    if (f) std::fclose(f);
  }
}

TEST(NacelleSimCli, DextarCrossingWritesCsvAndFigures) {
  const std::string dir = ::testing::TempDir() + "nacelle-dextar-test";
  const SimRun r = runSim("run dextar-crossing --csv " + dir + " --plots " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  FILE* csv = std::fopen((dir + "/dextar-crossing.csv").c_str(), "r");
  ASSERT_NE(csv, nullptr);
  int lines = 0;
  for (int ch = std::fgetc(csv); ch != EOF; ch = std::fgetc(csv)) lines += ch == '\n';
  std::fclose(csv);
  EXPECT_EQ(lines, 1 + 1000);  // header + 1 s at 1 kHz
  for (const char* name : {"dextar-crossing-torques.png", "dextar-crossing-joint-errors.png",
                           "dextar-crossing-delta-sigma.png", "dextar-crossing-path.png"}) {
    FILE* f = std::fopen((dir + "/" + name).c_str(), "rb");
    ASSERT_NE(f, nullptr) << name;
    std::fseek(f, 0, SEEK_END);
    EXPECT_GT(std::ftell(f), 10000) << name << " looks empty";
    std::fclose(f);
  }
}

TEST(NacelleSimCli, DextarCrossingMapGridAndPicture) {
  const std::string dir = ::testing::TempDir() + "nacelle-map-test";
  const SimRun r = runSim(
      "run dextar-crossing-map --durations 0.8,3.2 --magnitudes 0,2 --json "
      "--plots " +
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 4u);  // 2 durations × 2 signs
  int failed = 0;
  for (const auto& row : j["rows"]) {
    ASSERT_EQ(row["cells"].size(), 2u);
    EXPECT_TRUE(row["cells"][0]["crossed"].get<bool>());  // η = 0 always crosses here
    failed += row["cells"][1]["crossed"].get<bool>() ? 0 : 1;
  }
  EXPECT_EQ(failed, 1);  // only the slow crossing with the paper's (compressing) η
  // η = 0 under either sign is one crossing, run once: both rows show the same figures.
  for (std::size_t row = 0; row < 2; ++row) {
    const auto& plus = j["rows"][row];
    const auto& minus = j["rows"][row + 2];
    ASSERT_EQ(plus["sign"], 1);
    ASSERT_EQ(minus["sign"], -1);
    EXPECT_EQ(plus["duration"], minus["duration"]);
    EXPECT_EQ(plus["cells"][0]["max_joint_error_deg"], minus["cells"][0]["max_joint_error_deg"]);
  }
  FILE* f = std::fopen((dir + "/dextar-crossing-map.png").c_str(), "rb");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  // A sign of life on stderr while it runs (not a terminal here: a line per 10 %), ending at
  // every cell done; stdout stays the JSON alone.
  // 8 cells, of which the 2 at η = 0 and sign −1 are their sign +1 twins': 6 crossings run.
  EXPECT_NE(r.err.find("dextar-crossing-map: 6/6 cells (100 %)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cells/s"), std::string::npos) << r.err;
}

TEST(NacelleSimCli, BadInputIsOneLineNonZero) {
  struct Case {
    std::string args, words;
  };
  const Case cases[] = {
      {"kinematics --pose 1,abc,0", "'abc' is not a number"},
      {"kinematics --pose 1,nan,0", "not a finite number"},
      {"kinematics --pose 1,-0.5", "expected 3 comma-separated numbers"},
      {"kinematics --pose 1.0,-0.95,0", "unreachable"},
      {"kinematics --pose 0.3,-0.5,0", "stroke"},
      {"kinematics --robot foo --pose 1,-0.5,0", "unknown robot 'foo'"},
      {"kinematics --pose 1,-0.5,0 --config /nonexistent.yaml", "no such file"},
      {"distribute --pose 1.1,-0.6,0.3 --wrench 1,2", "--wrench: expected 3"},
      {"distribute --pose 1.1,-0.6,0.3 --wrench 1,2,3 --preload nan", "--preload"},
      {"distribute --pose 1.1,-0.6,0.3 --wrench 1,2,inf", "not a finite number"},
      {"forward --q 0.1,2.0,0.3,1.7", "no nacelle pose"},
      {"kinematics", "--pose is required"},
      {"frobnicate", ""},
      {"run move --from 1,-0.5,0 --to 1.1,-0.5,0 --duration 0", "--duration"},
      {"run move --from 1,-0.5,0 --to 1.1,-0.5,0 --duration 1 --profile zigzag", "unknown profile"},
      {"run move --from 1,-0.5,0 --to 1.1,-0.5,0 --duration 1 --strategy best", "unknown strategy"},
      {"run move --from 1,-0.5,0 --to 1.1,-0.95,0 --duration 1", "unreachable"},
      {"run move --from 1,-0.5,0 --to 1.1,-0.5,nan --duration 1", "not a finite number"},
      {"run dextar-crossing --eta 1", "--eta: expected 2"},
      {"run dextar-crossing --eta 1,nan", "not a finite number"},
      {"run dextar-crossing --eta 9,0", "beyond the torque limit"},
      {"run dextar-crossing --config /nonexistent.yaml", "no such file"},
      {"run dextar-crossing-map --durations 0.1", "--durations"},
      {"run dextar-crossing-map --magnitudes -1", "--magnitudes"},
      {"run dextar-crossing --loop springy", "--loop: expected rigid or compliant"},
      {"run dextar-crossing --stiffness-scale 0", "--stiffness-scale: expected 0.01 to 100"},
      {"run dextar-crossing --stiffness-scale nan", "--stiffness-scale"},
      {"run dextar-crossing --loop rigid --stiffness-scale 2", "the loop is rigid"},
      {"run dextar-crossing --tracker psychic", "--tracker: expected coasting or velocity"},
      {"run dextar-stiffness-map --loop rigid", "needs --loop compliant"},
      {"run dextar-stiffness-map --scales 0.3,200", "--scales"},
      {"run dextar-stiffness-map --duration 0.1", "--duration"},
  };
  for (const Case& c : cases) {
    const SimRun r = runSim(c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_TRUE(r.out.empty()) << c.args << ": stdout must stay clean, got " << r.out;
    EXPECT_NE(r.err.find(c.words), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << ": " << r.err;
  }
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string file = ::testing::TempDir() + name + "-" + std::to_string(::getpid()) + ".yaml";
  FILE* f = std::fopen(file.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return file;
}

TEST(NacelleSimCli, CheckProgramPreviewsEveryStrategyPerStep) {
  const SimRun r = runSim(std::string("check program ") + NACELLE_SOURCE_DIR +
                          "/resources/programs/archi-pick-and-back.yaml --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_EQ(j["force_limit"].get<double>(), 750.0);
  ASSERT_GE(j["steps"].size(), 6u);
  for (const auto& step : j["steps"])
    for (const char* name : {"two-arm", "min-2", "min-inf"})
      for (const char* key : {"peak_force", "rms_force", "peak_time", "peak_drive", "margin"})
        EXPECT_TRUE(step["predicted"][name][key].is_number()) << step["step"] << name << key;
  EXPECT_EQ(j["within_limit"].size(), 3u);
  EXPECT_GT(j["duration"].get<double>(), 5.0) << "two passes";
}

TEST(NacelleSimCli, CheckProgramRefusesTheStepThatLeavesTheWorkspace) {
  const std::string file = writeTemp("leaves",
                                     "format: nacelle-program\nversion: 1\nrobot: archi\nsteps:\n"
                                     "  - move: {pose: [1.2, -0.6, 0.3], duration: 0.8}\n"
                                     "  - dwell: 0.2\n"
                                     "  - move: {pose: [2.5, -0.6, 0.0], duration: 0.8}\n");
  const SimRun r = runSim("check program " + file);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("program refused: step 3 (move) at t = 1.800 s"), std::string::npos)
      << r.err;
  const SimRun bad = runSim("check program " + writeTemp("bad", "format: nacelle-program\n"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("version: missing"), std::string::npos) << bad.err;
}

TEST(NacelleSimCli, RunProgramMeasuresEveryMoveBesideItsPrediction) {
  const SimRun r = runSim(std::string("run program ") + NACELLE_SOURCE_DIR +
                          "/resources/programs/archi-pick-and-back.yaml --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  int moves = 0;
  for (const auto& step : j["steps"]) {
    if (step["kind"] != "move") {
      EXPECT_TRUE(step["measured"].empty());
      continue;
    }
    ++moves;
    for (const char* name : {"two-arm", "min-2", "min-inf"}) {
      const double measured = step["measured"][name]["peak_force"].get<double>();
      const double predicted = step["predicted"][name]["peak_force"].get<double>();
      EXPECT_NEAR(measured, predicted, 0.1 * predicted + 5.0) << step["step"] << " " << name;
      EXPECT_LT(step["measured"][name]["max_error_xy_mm"].get<double>(), 1.0);
    }
  }
  EXPECT_EQ(moves, 8) << "4 moves, 2 passes";
  // The whole program: the largest step peak, per strategy.
  for (const char* name : {"two-arm", "min-2", "min-inf"}) {
    double largest = 0.0;
    for (const auto& step : j["steps"])
      if (step["kind"] == "move")
        largest = std::max(largest, step["measured"][name]["peak_force"].get<double>());
    EXPECT_DOUBLE_EQ(j["total"]["measured"][name]["peak_force"].get<double>(), largest) << name;
    EXPECT_NEAR(j["total"]["measured"][name]["rms_force"].get<double>(),
                j["total"]["predicted"][name]["rms_force"].get<double>(),
                0.1 * j["total"]["predicted"][name]["rms_force"].get<double>() + 2.0)
        << name;
  }
  const SimRun one =
      runSim(std::string("run program ") + NACELLE_SOURCE_DIR +
             "/resources/programs/archi-pick-and-back.yaml --json --strategy min-inf");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto k = nlohmann::json::parse(one.out);
  EXPECT_TRUE(k["steps"][0]["measured"].contains("min-inf"));
  EXPECT_FALSE(k["steps"][0]["measured"].contains("min-2"));
}

TEST(NacelleSimCli, ProgramPreviewFigureAndCsvAreWritten) {
  const std::string dir = ::testing::TempDir() + "program-out-" + std::to_string(::getpid());
  const SimRun r = runSim(std::string("run program ") + NACELLE_SOURCE_DIR +
                          "/resources/programs/archi-pick-and-back.yaml --strategy min-2 --csv " +
                          dir + " --plots " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  FILE* png = std::fopen((dir + "/program-preview.png").c_str(), "rb");
  ASSERT_NE(png, nullptr);
  std::fseek(png, 0, SEEK_END);
  EXPECT_GT(std::ftell(png), 10000) << "a figure, not an empty file";
  std::fclose(png);
  FILE* csv = std::fopen((dir + "/preview.csv").c_str(), "r");
  ASSERT_NE(csv, nullptr);
  char header[256] = {};
  ASSERT_NE(std::fgets(header, sizeof header, csv), nullptr);
  std::fclose(csv);
  EXPECT_EQ(std::string(header).rfind("time,two-arm_F1,", 0), 0u) << header;
  EXPECT_NE(std::fopen((dir + "/measured-min-2-step1-pass1.csv").c_str(), "r"), nullptr);
  const SimRun bad = runSim(std::string("check program ") + NACELLE_SOURCE_DIR +
                            "/resources/programs/archi-pick-and-back.yaml --plots /proc/nope");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--plots"), std::string::npos) << bad.err;
}

TEST(NacelleSimCli, CheckProgramPreviewsADextarProgram) {
  const SimRun r = runSim(std::string("check program --robot dextar ") + NACELLE_SOURCE_DIR +
                          "/resources/programs/dextar-cross-and-back.yaml --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robot"], "dextar");
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_EQ(j["steps"][1]["kind"], "crossing");
  EXPECT_GT(j["total"]["predicted"]["peak_torque"].get<double>(), 0.1);
  EXPECT_EQ(j["torque_limit"].get<double>(), 8.0);
  const SimRun plots = runSim(std::string("check program --robot dextar ") + NACELLE_SOURCE_DIR +
                              "/resources/programs/dextar-cross-and-back.yaml --plots /tmp");
  EXPECT_EQ(plots.exit_code, 2) << "not silently ignored";
  EXPECT_NE(plots.err.find("run program writes them"), std::string::npos) << plots.err;
}

TEST(NacelleSimCli, RunProgramSimulatesADextarProgramThroughItsCrossing) {
  // One plant and one controller for the whole program (the shipped compliant loop): each
  // step starts where the last one ended, the crossing goes there and back, and each move's
  // measured torque is set beside its prediction.
  const SimRun run = runSim(std::string("run program --robot dextar ") + NACELLE_SOURCE_DIR +
                            "/resources/programs/dextar-cross-and-back.yaml --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_TRUE(j["completed"].get<bool>());
  EXPECT_TRUE(j["loop"]["compliant"].get<bool>());
  ASSERT_EQ(j["steps"].size(), 5u);
  for (const auto& step : j["steps"]) {
    ASSERT_TRUE(step.contains("measured")) << step["step"];
    if (step["kind"] == "crossing") {
      EXPECT_EQ(step["measured"]["assembly_mode_changes"].get<int>(), 2);
      EXPECT_LT(step["measured"]["max_joint_error_deg"].get<double>(), 2.0);
    } else {
      EXPECT_EQ(step["measured"]["assembly_mode_changes"].get<int>(), 0) << step["step"];
      EXPECT_EQ(step["measured"]["saturated_ms"].get<double>(), 0.0) << step["step"];
    }
    if (step["kind"] == "move" && step["predicted"]["peak_torque"].get<double>() > 0.1) {
      // The model predicts the general model's torque; the controller adds its feedback and
      // the plant is 5 % heavier: within 50 % + 0.1 N*m on these small moves.
      const double predicted = step["predicted"]["peak_torque"].get<double>();
      EXPECT_NEAR(step["measured"]["peak_torque"].get<double>(), predicted, 0.5 * predicted + 0.1)
          << step["step"];
      EXPECT_LT(step["measured"]["max_position_error_mm"].get<double>(), 1.0);
    }
  }
  EXPECT_GT(j["total"]["measured"]["peak_torque"].get<double>(), 8.0) << "the crossing's";
  // repeat: 2 — the preview lists the identical second pass once; the robot runs it twice.
  const std::string twice = ::testing::TempDir() + "dextar-twice.yaml";
  {
    std::ifstream in(std::string(NACELLE_SOURCE_DIR) +
                     "/resources/programs/dextar-cross-and-back.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t at = text.find("repeat: 1");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 9, "repeat: 2");
    std::ofstream(twice) << text;
  }
  const SimRun two = runSim("run program --robot dextar " + twice + " --json");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const auto k = nlohmann::json::parse(two.out);
  EXPECT_EQ(k["steps"][1]["measured"]["assembly_mode_changes"].get<int>(), 4) << "two crossings";
  EXPECT_EQ(k["total"]["measured"]["assembly_mode_changes"].get<int>(), 4);
  EXPECT_GT(k["total"]["measured"]["saturated_ms"].get<double>(),
            1.5 * j["total"]["measured"]["saturated_ms"].get<double>());
  const SimRun text = runSim(std::string("run program --robot dextar ") + NACELLE_SOURCE_DIR +
                             "/resources/programs/dextar-cross-and-back.yaml");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("crossed and back"), std::string::npos) << text.out;
  // Every cycle to CSV (2.4 s at 1 kHz) and the torque figure.
  const std::string dir = ::testing::TempDir() + "dextar-program-out-" + std::to_string(::getpid());
  const SimRun files =
      runSim(std::string("run program --robot dextar ") + NACELLE_SOURCE_DIR +
             "/resources/programs/dextar-cross-and-back.yaml --csv " + dir + " --plots " + dir);
  ASSERT_EQ(files.exit_code, 0) << files.err;
  std::ifstream csv(dir + "/dextar-program.csv");
  std::string header;
  ASSERT_TRUE(std::getline(csv, header));
  EXPECT_EQ(header.rfind("time,step,pass,x_desired,y_desired,x,y,x_estimate,y_estimate,", 0), 0u)
      << header;
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 2400);
  std::ifstream png(dir + "/dextar-program-torques.png", std::ios::binary | std::ios::ate);
  ASSERT_TRUE(png.good());
  EXPECT_GT(static_cast<long>(png.tellg()), 10000) << "a figure, not an empty file";
  const SimRun strategy = runSim(std::string("run program --robot dextar ") + NACELLE_SOURCE_DIR +
                                 "/resources/programs/dextar-cross-and-back.yaml --strategy min-2");
  EXPECT_EQ(strategy.exit_code, 2);
  EXPECT_NE(strategy.err.find("no force distribution"), std::string::npos) << strategy.err;
}

}  // namespace
