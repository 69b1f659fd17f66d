// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-sim identify as a script runs it: a plant whose drives differ, the report's contract,
// the identified config loadable, and the exit codes.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "config/archi_config.hpp"
#include "config/dextar_config.hpp"
#include "experiment/archi_move_experiment.hpp"
#include "experiment/dextar_crossing_experiment.hpp"
#include "support/plant_truth_config.hpp"
#include "trajectory/archi_paper_move.hpp"

namespace {

struct SimRun {
  int exit_code = -1;
  std::string out, err;
};

SimRun runSim(const std::string& args) {
  const std::string err_file =
      ::testing::TempDir() + "nacelle-sim-identify-stderr-" + std::to_string(::getpid()) + ".txt";
  const std::string command = std::string(NACELLE_SIM_PATH) + " " + args + " 2>" + err_file;
  SimRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  std::array<char, 4096> buffer;
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_file);
  run.err.assign(std::istreambuf_iterator<char>(err), {});
  return run;
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) /
                   ("nacelle-identify-" + std::to_string(::getpid())) / name;
  std::filesystem::create_directories(dir);
  return dir;
}

/// The shipped ARCHI config with `from` replaced by `to`, written into `dir`.
std::filesystem::path configWith(const std::filesystem::path& dir, const std::string& from,
                                 const std::string& to) {
  std::ifstream in(std::string(NACELLE_SOURCE_DIR) + "/resources/robots/archi.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  const auto path = dir / "robot.yaml";
  std::ofstream(path) << s;
  return path;
}

const std::string kMismatch =
    "  mismatch:            {value: 0.03,   unit: \"1\", source: assumed}\n";

/// A robot whose drives differ from each other, each its own mass and friction, and whose
/// nacelle is heavier than the model by more than the mismatch. The arm mass is the model's, so
/// each carriage's identified mass (the drive's moving mass less the nominal half arm) is the
/// plant's own.
std::filesystem::path robotWhoseDrivesDiffer(const std::filesystem::path& dir) {
  return configWith(
      dir, kMismatch,
      kMismatch +
          "  plant:\n"
          "    masses:\n"
          "      carriage_mass: {value: [3.0, 3.5, 3.2, 2.8], unit: kg, source: assumed}\n"
          "      nacelle_mass: {value: 1.45, unit: kg, source: assumed}\n"
          "      arm_mass: {value: 0.3, unit: kg, source: assumed}\n"
          "      nacelle_inertia: {value: 0.013, unit: kg*m^2, source: assumed}\n"
          "    friction:\n"
          "      viscous: {value: [6, 11, 8.5, 9], unit: N*s/m, source: assumed}\n"
          "      coulomb: {value: [4.5, 7.5, 6, 8], unit: N, source: assumed}\n");
}

TEST(NacelleSimIdentify, RecoversAPlantWhoseDrivesDiffer) {
  // Each drive its own mass and friction; the nacelle heavier than the model by more than the
  // mismatch. The arm mass is the model's, so each carriage's identified mass (the drive's
  // moving mass less the nominal half arm) is the plant's own.
  const auto dir = scratch("differ");
  const auto config = robotWhoseDrivesDiffer(dir);
  const SimRun r =
      runSim("identify --config " + config.string() + " --out " + dir.string() + " --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream report_file(dir / "report.json");
  const nlohmann::json report = nlohmann::json::parse(report_file);
  EXPECT_LE(report["condition_number"].get<double>(), 100.0);
  EXPECT_LE(report["validation"]["rms_error_percent"].get<double>(), 10.0);
  ASSERT_TRUE(report["offsets"].is_array());
  const auto& p = report["parameters"];
  const auto expect = [&](const std::string& key, int i, double truth) {
    const auto& entry = p[key];
    const bool drive = i >= 0;
    const auto pick = [&](const nlohmann::json& v) {
      return drive ? v[static_cast<std::size_t>(i)] : v;
    };
    ASSERT_TRUE(pick(entry["base"]).get<bool>()) << key << " " << i;
    EXPECT_NEAR(pick(entry["identified"]).get<double>(), truth, 0.02 * truth) << key << " " << i;
    EXPECT_LT(pick(entry["sigma_percent"]).get<double>(), 10.0) << key << " " << i;
  };
  const double carriage[] = {3.0, 3.5, 3.2, 2.8}, viscous[] = {6, 11, 8.5, 9},
               coulomb[] = {4.5, 7.5, 6, 8};
  for (int i = 0; i < 4; ++i) {
    expect("masses.carriage_mass", i, carriage[i]);
    expect("friction.viscous", i, viscous[i]);
    expect("friction.coulomb", i, coulomb[i]);
  }
  expect("masses.nacelle_mass", -1, 1.45);
  expect("masses.nacelle_inertia", -1, 0.013);
  EXPECT_FALSE(p["masses.arm_mass"]["base"].get<bool>());
  EXPECT_TRUE(p["masses.arm_mass"]["identified"].is_null());

  // A robot config nacelle-rt can start on, its identified values saying so.
  const nacelle::config::ArchiConfig identified =
      nacelle::config::loadArchiConfig(dir / "identified.yaml");
  EXPECT_NEAR(identified.model.carriage_mass, (3.0 + 3.5 + 3.2 + 2.8) / 4, 0.02 * 3.1);
  EXPECT_NEAR(identified.model.nacelle_mass, 1.45, 0.02 * 1.45);
  std::ifstream yaml(dir / "identified.yaml");
  const std::string text((std::istreambuf_iterator<char>(yaml)), {});
  EXPECT_NE(text.find("source: identified"), std::string::npos);
  EXPECT_NE(text.find("nominal: 3.15"), std::string::npos);
  // The plant's truth goes along: the identified config drives the same simulated robot.
  EXPECT_EQ(identified.plant.values.carriage_mass, nacelle::archi::DriveVector(3.0, 3.5, 3.2, 2.8));
  std::filesystem::remove_all(dir);
}

/// RMS over the paper's move (and its settling) of the true tracking error in x and y (m):
/// desired against the plant's pose, so the controller's own estimate cannot flatter it.
double paperMoveRmsError(const nacelle::config::ArchiConfig& c) {
  const nacelle::experiment::MoveRun run = nacelle::experiment::runArchiMove(
      c.model, c.control, c.plant, nacelle::trajectory::archiPaperMove(), {});
  EXPECT_TRUE(run.summary.plant_healthy);
  double squares = 0.0;
  for (const auto& s : run.samples) squares += (s.desired - s.actual).head<2>().squaredNorm();
  return std::sqrt(squares / static_cast<double>(run.samples.size()));
}

TEST(NacelleSimIdentify, TheIdentifiedModelTracksThePapersMoveAsTheTrueModelDoes) {
  // The shipped robot, its plant heavier and stickier than the model by the mismatch. The
  // identified config keeps that plant (simulation.plant: pinned) and the gains; only the
  // controller's model changes. Compared with the controller given the plant's own values: the
  // best any identification can do. (Not with the nominal model alone: its 3 % too light
  // inertia happens to offset most of the controller's own one-period lag, and it tracks this
  // move better than the true model: 25.5 against 33.8 µm RMS.)
  const auto dir = scratch("tracking");
  const SimRun r = runSim("identify --out " + dir.string() + " --seed 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nacelle::config::ArchiConfig nominal = nacelle::config::loadArchiConfig(
      std::string(NACELLE_SOURCE_DIR) + "/resources/robots/archi.yaml");
  const nacelle::config::ArchiConfig identified =
      nacelle::config::loadArchiConfig(dir / "identified.yaml");
  EXPECT_EQ(identified.control.natural_frequency, nominal.control.natural_frequency);
  const nacelle::plant::ArchiPlantTruth truth =
      nacelle::plant::plantTruth(nominal.model, nominal.plant);
  const nacelle::plant::ArchiPlantTruth kept =
      nacelle::plant::plantTruth(identified.model, identified.plant);
  EXPECT_EQ(kept.carriage_mass, truth.carriage_mass) << "the same plant";
  EXPECT_EQ(kept.nacelle_mass, truth.nacelle_mass);
  EXPECT_EQ(kept.coulomb_friction, truth.coulomb_friction);
  nacelle::config::ArchiConfig exact = identified;  // the same plant, the true model
  exact.model.carriage_mass = truth.carriage_mass[0];
  exact.model.nacelle_mass = truth.nacelle_mass;
  exact.model.arm_mass = truth.arm_mass;
  exact.model.nacelle_inertia = truth.nacelle_inertia;
  exact.model.viscous_friction = truth.viscous_friction[0];
  exact.model.coulomb_friction = truth.coulomb_friction[0];
  const double with_nominal = paperMoveRmsError(nominal),
               with_identified = paperMoveRmsError(identified),
               with_truth = paperMoveRmsError(exact);
  std::printf(
      "paper move, RMS tracking error: nominal model %.4f mm, identified %.4f mm, "
      "true %.4f mm\n",
      1e3 * with_nominal, 1e3 * with_identified, 1e3 * with_truth);
  EXPECT_LE(with_identified, 1.05 * with_truth);
  std::filesystem::remove_all(dir);
}

TEST(NacelleSimIdentify, OnAPlantFarFromTheModelTheIdentifiedOneTracksAThirdBetter) {
  // The target, on a robot whose model is 20 % off (masses, inertia and friction of
  // the plant 1.2 times the config's): the paper's move with the identified config against the
  // nominal one, the same plant and gains.
  const auto dir = scratch("far");
  const auto config = configWith(
      dir, kMismatch, "  mismatch:            {value: 0.20,   unit: \"1\", source: assumed}\n");
  const SimRun r =
      runSim("identify --config " + config.string() + " --out " + dir.string() + " --seed 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nacelle::config::ArchiConfig nominal = nacelle::config::loadArchiConfig(config);
  const nacelle::config::ArchiConfig identified =
      nacelle::config::loadArchiConfig(dir / "identified.yaml");
  const double with_nominal = paperMoveRmsError(nominal),
               with_identified = paperMoveRmsError(identified);
  std::printf("20 %% off: paper move RMS tracking error, nominal %.4f mm, identified %.4f mm\n",
              1e3 * with_nominal, 1e3 * with_identified);
  EXPECT_LE(with_identified, 0.7 * with_nominal);
  std::filesystem::remove_all(dir);
}

TEST(NacelleSimIdentify, DextarsMotorsAndPlatformComeOutOfTheirOwnTruth) {
  // Each motor its own inertia and friction, a viscous friction the paper's model lacks, a
  // heavier platform: set per parameter in the simulated five-bar.
  const auto dir = scratch("dextar");
  const auto config = dir / "dextar.yaml";
  ASSERT_TRUE(nacelle::testing::writeConfigWithPlant(
      NACELLE_SOURCE_DIR, "dextar",
      "  plant:\n"
      "    motor_inertia: {value: [0.0150, 0.0131], unit: kg*m^2, source: assumed}\n"
      "    coulomb:       {value: [0.33, 0.41], unit: N*m, source: assumed}\n"
      "    viscous:       {value: [0.004, 0.006], unit: N*m*s/rad, source: assumed}\n"
      "    platform_mass: {value: 0.58, unit: kg, source: assumed}\n",
      config));
  // Seeds 1, 3, 4 and 5 give every inertia, Coulomb friction and the platform mass within
  // 1.2 % of this truth; seed 2 gives motor 2's inertia −2.7 % and the platform +2.7 % (they
  // trade against each other in that run). Seed 1 here, the 2 % asserted.
  const SimRun r = runSim("identify --robot dextar --config " + config.string() + " --out " +
                          dir.string() + " --seed 1");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  std::ifstream report_file(dir / "report.json");
  const nlohmann::json report = nlohmann::json::parse(report_file);
  EXPECT_LE(report["condition_number"].get<double>(), 100.0);
  EXPECT_LE(report["validation"]["rms_error_percent"].get<double>(), 10.0);
  const auto& p = report["parameters"];
  const auto near = [&](const std::string& key, int i, double truth, double share) {
    const auto& v =
        i < 0 ? p[key]["identified"] : p[key]["identified"][static_cast<std::size_t>(i)];
    EXPECT_NEAR(v.get<double>(), truth, share * truth) << key << " " << i;
  };
  near("model.motor_inertia", 0, 0.0150, 0.02);
  near("model.motor_inertia", 1, 0.0131, 0.02);
  near("model.coulomb", 0, 0.33, 0.02);
  near("model.coulomb", 1, 0.41, 0.02);
  near("model.platform_mass", -1, 0.58, 0.02);
  // Viscous friction is poorly seen: over seeds 1-5 it comes out 0.003-0.008 for truths of
  // 0.004 and 0.006 (a torque of a few hundredths of a N·m at the run's speeds, against
  // 0.3-0.4 of Coulomb); held to what is measured, not to the 2 %.
  near("model.viscous", 0, 0.004, 0.5);
  near("model.viscous", 1, 0.006, 0.5);
  // A robot config nacelle-rt can start on, each motor its own identified values.
  const nacelle::config::DextarConfig identified =
      nacelle::config::loadDextarConfig(dir / "identified.yaml");
  EXPECT_NEAR(identified.control.motor_inertia[0], 0.0150, 0.02 * 0.0150);
  EXPECT_NEAR(identified.control.motor_inertia[1], 0.0131, 0.02 * 0.0131);
  EXPECT_NEAR(identified.plant.platform_mass, 0.58, 1e-12) << "the same plant goes along";
  // The shipped robot has no viscous friction: the fit's slightly negative one is held at 0,
  // never written below it.
  const auto shipped = scratch("dextar-shipped");
  const SimRun s = runSim("identify --robot dextar --out " + shipped.string());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const nacelle::config::DextarConfig again =
      nacelle::config::loadDextarConfig(shipped / "identified.yaml");
  for (int i = 0; i < 2; ++i) EXPECT_GE(again.control.viscous[i], 0.0);
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(shipped);
}

TEST(NacelleSimIdentify, DriveOffsetsOfMillimetresAreCalibratedFirstAndReported) {
  // Offsets of up to 5 mm in the plant's sensors: read as they are, the identification's
  // kinematics are millimetres off and its validation error was 14 %.
  const auto dir = scratch("offsets");
  const auto config =
      configWith(dir, "[20.0e-6, -10.0e-6, 15.0e-6, -5.0e-6]", "[5.0e-3, -5.0e-3, 2.0e-3, 4.0e-3]");
  const SimRun r = runSim("identify --config " + config.string() + " --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream report_file(dir / "report.json");
  const nlohmann::json report = nlohmann::json::parse(report_file);
  ASSERT_EQ(report["offsets"].size(), 4u);
  const double truth[4] = {3.5e-3, -6.5e-3, 0.5e-3, 2.5e-3};  // less their mean, 1.5 mm
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(report["offsets"][i].get<double>(), truth[i], 0.5e-3) << "drive " << i + 1;
  EXPECT_LE(report["validation"]["rms_error_percent"].get<double>(), 10.0);
  const auto& carriage = report["parameters"]["masses.carriage_mass"]["identified"];
  for (int i = 0; i < 4; ++i)  // the plant: the model's 3.15 kg times the 3 % mismatch
    EXPECT_NEAR(carriage[i].get<double>(), 3.15 * 1.03, 0.02 * 3.15 * 1.03) << "drive " << i + 1;
  std::filesystem::remove_all(dir);
}

/// RMS of the true joint error over the DexTAR crossing (rad), with η = 0: it crosses.
double crossingRmsError(const nacelle::config::DextarConfig& c) {
  const nacelle::experiment::CrossingRun run =
      nacelle::experiment::runCrossing(c.model, c.control, c.plant, {});
  EXPECT_TRUE(run.summary.crossed);
  double squares = 0.0;
  for (const auto& s : run.samples) squares += s.error.squaredNorm();
  return std::sqrt(squares / static_cast<double>(run.samples.size()));
}

TEST(NacelleSimIdentify, OnADextarFarFromItsModelTheIdentifiedOneCrossesWithLessError) {
  // The five-bar's plant 1.2 times its model (inertias, friction, platform): the crossing and
  // return with the identified config against the nominal one, same plant and gains.
  const auto dir = scratch("dextar-far");
  std::ifstream in(std::string(NACELLE_SOURCE_DIR) + "/resources/robots/dextar.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string from = "mismatch:           {value: 0.05";
  ASSERT_NE(yaml.find(from), std::string::npos);
  yaml.replace(yaml.find(from), from.size(), "mismatch:           {value: 0.20");
  const auto config = dir / "dextar.yaml";
  std::ofstream(config) << yaml;
  const SimRun r =
      runSim("identify --robot dextar --config " + config.string() + " --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double with_nominal = crossingRmsError(nacelle::config::loadDextarConfig(config));
  const double with_identified =
      crossingRmsError(nacelle::config::loadDextarConfig(dir / "identified.yaml"));
  std::printf("DexTAR 20 %% off: crossing RMS joint error, nominal %.4f deg, identified %.4f deg\n",
              with_nominal * 180.0 / 3.141592653589793,
              with_identified * 180.0 / 3.141592653589793);
  EXPECT_LE(with_identified, 0.7 * with_nominal);
  std::filesystem::remove_all(dir);
}

TEST(NacelleSimIdentify, BadInputExits2AndARobotThatCannotBeExcitedExits3) {
  const auto dir = scratch("bad");
  EXPECT_EQ(runSim("identify --config /nonexistent.yaml --out " + dir.string()).exit_code, 2);
  EXPECT_EQ(runSim("identify --seed 1").exit_code, 2) << "--out is required";
  EXPECT_EQ(runSim("identify --out " + dir.string() + " --seed -3").exit_code, 2);
  // Drives too weak to move the robot measurably beyond their friction: no excitation fits.
  const auto weak = configWith(dir, "max_force: {value: 750", "max_force: {value: 13");
  const SimRun r = runSim("identify --config " + weak.string() + " --out " + dir.string());
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("cannot identify: no excitation within the limits"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "identified.yaml"));
  std::filesystem::remove_all(dir);
}

/// excite → run (each file) → solve in `dir` for the robot `config` (empty: shipped).
void runSteps(const std::filesystem::path& dir, const std::string& config) {
  const std::string robot = config.empty() ? "" : " --config " + config;
  SimRun r = runSim("identify excite" + robot + " --out " + dir.string() +
                    " --periods 2 --validation-periods 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("condition number"), std::string::npos) << r.out;
  for (const char* run : {"excitation", "validation"}) {
    r = runSim("identify run" + robot + " --excitation " +
               (dir / (std::string(run) + ".json")).string() + " --out " +
               (dir / (std::string(run) + ".csv")).string());
    ASSERT_EQ(r.exit_code, 0) << run << ": " << r.err;
  }
  r = runSim("identify solve" + robot + " --excitation-run " + (dir / "excitation.csv").string() +
             " --validation-run " + (dir / "validation.csv").string() + " --out " +
             (dir / "solved").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

TEST(NacelleSimIdentify, ItsStepsRunApartRecoverTheTruthAndRefuseWhatIsNotTheirs) {
  // excite → run → solve → validate, as a lab runs them with a machine's recordings in the
  // middle; on the plant whose drives differ.
  const auto dir = scratch("steps");
  const auto config = robotWhoseDrivesDiffer(dir);
  const std::string robot = " --config " + config.string();
  runSteps(dir, config.string());
  std::ifstream report_file(dir / "solved" / "report.json");
  const nlohmann::json report = nlohmann::json::parse(report_file);
  const auto& p = report["parameters"];
  const double carriage[] = {3.0, 3.5, 3.2, 2.8}, coulomb[] = {4.5, 7.5, 6, 8};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(p["masses.carriage_mass"]["identified"][i].get<double>(), carriage[i],
                0.02 * carriage[i]);
    EXPECT_NEAR(p["friction.coulomb"]["identified"][i].get<double>(), coulomb[i],
                0.02 * coulomb[i]);
  }
  EXPECT_NEAR(p["masses.nacelle_mass"]["identified"].get<double>(), 1.45, 0.02 * 1.45);
  EXPECT_LE(report["validation"]["rms_error_percent"].get<double>(), 1.0);

  // validate predicts with a config as the controller holds it: one mass and friction for all
  // four drives (their mean). On this plant that mean is 17 % off the forces, as the nominal
  // is: what the drives' own values (report.json) are for. On the shipped robot, whose drives
  // are alike, the identified config predicts a run it never saw within a fraction of the
  // nominal's error.
  const auto alike = scratch("steps-alike");
  runSteps(alike, "");
  SimRun r =
      runSim("identify validate --identified " + (alike / "solved" / "identified.yaml").string() +
             " --recording " + (alike / "validation.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  double identified = 0.0, nominal = 0.0;
  const std::size_t colon = r.out.find(": ");
  ASSERT_NE(colon, std::string::npos) << r.out;
  ASSERT_EQ(std::sscanf(r.out.c_str() + colon + 2, "%lf %% with %*s %lf", &identified, &nominal), 2)
      << r.out;
  EXPECT_LT(identified, 1.0) << r.out;
  EXPECT_GT(nominal, 3.0 * identified) << r.out;
  std::filesystem::remove_all(alike);

  // What is not theirs: another robot's recording, an excitation that does not start at rest,
  // a file that is not an excitation.
  r = runSim("identify solve --robot dextar --excitation-run " + (dir / "excitation.csv").string() +
             " --validation-run " + (dir / "validation.csv").string() + " --out " +
             (dir / "wrong").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a recording of this robot"), std::string::npos) << r.err;
  std::ifstream in(dir / "excitation.json");
  nlohmann::json e = nlohmann::json::parse(in);
  e["a"][0][0] = e["a"][0][0].get<double>() + 0.01;
  std::ofstream(dir / "jump.json") << e.dump();
  r = runSim("identify run" + robot + " --excitation " + (dir / "jump.json").string() + " --out " +
             (dir / "jump.csv").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("rest"), std::string::npos) << r.err;
  std::ofstream(dir / "nothing.json") << "{\"format\": \"nacelle-program\"}";
  r = runSim("identify run" + robot + " --excitation " + (dir / "nothing.json").string() +
             " --out " + (dir / "x.csv").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not an excitation"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.csv"));
  std::filesystem::remove_all(dir);
}

}  // namespace
