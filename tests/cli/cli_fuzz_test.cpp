// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 24, "keep it found", the process part: a small seeded sample of mutated robot configs
// and programs, and random command lines, run through the real nacelle-sim, nacelle-rt and
// nacelle-ctl. None may die of a signal, hang (killed after a few seconds: a failure) or exit
// other than 0-3; a file the loader refuses is refused by the program with exit 2 and the
// loader's message, never an "internal error".
#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "config/archi_config.hpp"
#include "config/config_error.hpp"
#include "config/dextar_config.hpp"
#include "config/program_file.hpp"
#include "config/resource_paths.hpp"
#include "support/fuzz_corpus.hpp"

extern char** environ;

namespace nacelle::config {
namespace {

using nacelle::testing::FuzzRng;
using nacelle::testing::Mutant;
using nacelle::testing::mutants;
using nacelle::testing::readWholeFile;

struct Outcome {
  int code = -1;      ///< exit code; -1 while running
  int signal = 0;     ///< the signal that ended it, 0 if none
  bool hung = false;  ///< still running at the deadline (then killed)
  std::string err;    ///< its stderr
};

std::string scratch(const std::string& name) {
  return ::testing::TempDir() + "nacelle-cli-fuzz-" + std::to_string(::getpid()) + "-" + name;
}

pid_t start(const std::string& program, const std::vector<std::string>& args,
            const std::string& err_file) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0600);
  std::vector<char*> argv{const_cast<char*>(program.c_str())};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return error == 0 ? pid : -1;
}

/// Waits for `pid` up to `timeout`; `outcome.code` stays -1 if it is still running.
void await(pid_t pid, std::chrono::milliseconds timeout, Outcome& outcome) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
      outcome.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return;
    }
    if (std::chrono::steady_clock::now() >= end) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void kill9(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

/// Runs `program args` to its end, killed (hung) after `timeout`.
Outcome run(const std::string& program, const std::vector<std::string>& args,
            std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  const std::string err_file = scratch("stderr.txt");
  Outcome outcome;
  const pid_t pid = start(program, args, err_file);
  if (pid < 0) {
    ADD_FAILURE() << "could not start " << program;
    return outcome;
  }
  await(pid, timeout, outcome);
  if (outcome.code < 0) {
    outcome.hung = true;
    kill9(pid);
  }
  outcome.err = readWholeFile(err_file);
  return outcome;
}

std::string describe(const std::vector<std::string>& args) {
  std::string out;
  for (const std::string& a : args) out += " '" + a.substr(0, 80) + "'";
  return out;
}

/// What every run must be: ended by itself, with 0-3, and never an internal error.
void expectSane(const Outcome& o, const std::string& command, const std::string& how = "") {
  EXPECT_FALSE(o.hung) << command << " hung (killed)\nafter: " << how;
  EXPECT_EQ(o.signal, 0) << command << " died of signal " << o.signal << "\n"
                         << o.err << "\nafter: " << how;
  EXPECT_TRUE(o.hung || (o.code >= 0 && o.code <= 3)) << command << " exit " << o.code << "\n"
                                                      << o.err << "\nafter: " << how;
  for (const char* never : {"internal error", "terminate called", "yaml-cpp", "bad conversion"})
    EXPECT_EQ(o.err.find(never), std::string::npos)
        << command << ": " << o.err << "\nafter: " << how;
}

/// The loader's verdict on `file`: "" if it loads, else its message.
template <class Load>
std::string verdict(Load load, const std::string& file) {
  try {
    load(file);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// A file the loader refuses: exit 2, and the loader's own words on stderr.
void expectRefusedAsTheLoaderSays(const Outcome& o, const std::string& refusal,
                                  const std::string& command, const std::string& how) {
  if (refusal.empty() || o.hung) return;
  EXPECT_EQ(o.code, 2) << command << "\n" << o.err << "\nafter: " << how;
  EXPECT_NE(o.err.find(refusal), std::string::npos)
      << command << " said:\n"
      << o.err << "\nthe loader: " << refusal << "\nafter: " << how;
}

/// nacelle-rt with `config`: refused with exit 2 as the loader says, or running after a moment
/// and stopping cleanly on SIGTERM.
void runRt(const std::string& robot, const std::string& config, const std::string& refusal,
           const std::string& how, int index) {
  const std::string name = "cli-fuzz-" + std::to_string(::getpid()) + "-" + std::to_string(index);
  const std::vector<std::string> args = {
      "--robot",    robot, "--config",     config,
      "--name",     name,  "--parent-pid", std::to_string(::getpid()),
      "--priority", "0",   "--cpu",        "-1"};
  const std::string command = "nacelle-rt" + describe(args);
  const std::string err_file = scratch("rt-stderr.txt");
  const pid_t pid = start(NACELLE_RT_PATH, args, err_file);
  ASSERT_GT(pid, 0);
  Outcome o;
  // A refused config exits at once; one that loads runs until it is told to stop.
  await(pid, std::chrono::milliseconds(refusal.empty() ? 400 : 3000), o);
  if (o.code < 0) {
    EXPECT_TRUE(refusal.empty()) << command << " runs a config the loader refuses: " << refusal;
    ::kill(pid, SIGTERM);
    await(pid, std::chrono::seconds(3), o);
    if (o.code < 0) {
      o.hung = true;
      kill9(pid);
    } else {
      EXPECT_EQ(o.code, 0) << command << " on SIGTERM\n" << readWholeFile(err_file);
    }
  }
  o.err = readWholeFile(err_file);
  ::shm_unlink(("/nacelle-" + name).c_str());
  expectSane(o, command, how);
  expectRefusedAsTheLoaderSays(o, refusal, command, how);
}

/// Sums a program's moving time, what nacelle-sim's preview and run cost.
double movingSeconds(const program::Program& p) {
  double total = 0.0;
  for (const program::Step& s : p.steps)
    if (s.kind == program::StepKind::kMove || s.kind == program::StepKind::kCrossing)
      total += s.kind == program::StepKind::kMove ? s.duration : 1.0;
  return total * p.repeat;
}

constexpr std::size_t kConfigsPerRobot = 16;
constexpr std::size_t kProgramsPerSeed = 10;

TEST(CliFuzz, MutatedRobotConfigsAreRunOrRefusedByEveryProgram) {
  int index = 0, loaded = 0, refused = 0;
  for (const std::string robot : {"archi", "dextar"}) {
    const bool dextar = robot == "dextar";
    const std::string file = scratch(robot + ".yaml");
    for (const Mutant& m : mutants(readWholeFile(defaultRobotConfig(robot).string()), 0xC11 + index,
                                   kConfigsPerRobot)) {
      {
        std::filesystem::remove(file);  // not truncated: see config_fuzz_test
        std::ofstream(file, std::ios::binary) << m.text;
      }
      const std::string refusal =
          dextar ? verdict([](const std::string& f) { loadDextarConfig(f); }, file)
                 : verdict([](const std::string& f) { loadArchiConfig(f); }, file);
      const std::vector<std::string> sim =
          dextar ? std::vector<std::string>{"run", "dextar-crossing", "--config", file}
                 : std::vector<std::string>{"run", "archi-paper", "--config", file};
      const Outcome o = run(NACELLE_SIM_PATH, sim);
      expectSane(o, "nacelle-sim" + describe(sim), m.how);
      expectRefusedAsTheLoaderSays(o, refusal, "nacelle-sim" + describe(sim), m.how);
      runRt(robot, file, refusal, m.how, index++);
      ++(refusal.empty() ? loaded : refused);
      if (HasFailure()) return;
    }
  }
  // Both sides of the sample are exercised: configs that run and configs that are refused.
  EXPECT_GT(loaded, 1);
  EXPECT_GT(refused, 1);
  std::printf("%d configs ran, %d were refused\n", loaded, refused);
}

TEST(CliFuzz, MutatedProgramsAreCheckedAndRunOrRefused) {
  int loaded = 0, refused = 0, skipped = 0;
  for (const std::string robot : {"archi", "dextar"}) {
    const std::string seed =
        (resourceDir() / "programs" /
         (robot == "archi" ? "archi-pick-and-back.yaml" : "dextar-cross-and-back.yaml"))
            .string();
    const std::string file = scratch(robot + "-program.yaml");
    // nacelle-ctl's program check previews from a running machine: one for the sample.
    const std::string name = "cli-fuzz-" + std::to_string(::getpid()) + "-" + robot + "-ctl";
    const std::string rt_err = scratch(robot + "-ctl-rt.txt");
    const pid_t rt = start(NACELLE_RT_PATH,
                           {"--robot", robot, "--name", name, "--parent-pid",
                            std::to_string(::getpid()), "--priority", "0", "--cpu", "-1"},
                           rt_err);
    ASSERT_GT(rt, 0);
    bool up = false;
    for (int i = 0; i < 100 && !up; ++i)
      up = run(NACELLE_CTL_PATH, {"--name", name, "status"}).code == 0;
    ASSERT_TRUE(up) << readWholeFile(rt_err);
    for (const Mutant& m : mutants(readWholeFile(seed), 0x960 + robot.size(), kProgramsPerSeed)) {
      {
        std::filesystem::remove(file);  // not truncated: see config_fuzz_test
        std::ofstream(file, std::ios::binary) << m.text;
      }
      std::string refusal;
      double seconds = 0.0;
      try {
        seconds = movingSeconds(loadProgram(file, robot));
      } catch (const ConfigError& e) {
        refusal = e.what();
      }
      // The preview and the run cost time in proportion to the moves (a valid program may
      // repeat a cycle for hours): those the sample keeps are short.
      if (seconds > 30.0) {
        ++skipped;
        continue;
      }
      ++(refusal.empty() ? loaded : refused);
      for (const char* verb : {"check", "run"}) {
        const std::vector<std::string> args = {verb, "program", "--robot", robot, file};
        const Outcome o = run(NACELLE_SIM_PATH, args);
        expectSane(o, "nacelle-sim" + describe(args), m.how);
        expectRefusedAsTheLoaderSays(o, refusal, "nacelle-sim" + describe(args), m.how);
      }
      const std::vector<std::string> ctl = {"--name", name, "program", "check", file};
      const Outcome o = run(NACELLE_CTL_PATH, ctl);
      expectSane(o, "nacelle-ctl" + describe(ctl), m.how);
      expectRefusedAsTheLoaderSays(o, refusal, "nacelle-ctl" + describe(ctl), m.how);
      if (HasFailure()) break;
    }
    ::kill(rt, SIGTERM);
    Outcome stopped;
    await(rt, std::chrono::seconds(3), stopped);
    if (stopped.code < 0) kill9(rt);
    ::shm_unlink(("/nacelle-" + name).c_str());
    EXPECT_EQ(stopped.code, 0) << "nacelle-rt on SIGTERM: " << readWholeFile(rt_err);
    if (HasFailure()) return;
  }
  EXPECT_GT(loaded, 1);
  EXPECT_GT(refused, 1);
  std::printf("%d programs ran, %d were refused, %d too long to sample\n", loaded, refused,
              skipped);
}

TEST(CliFuzz, AStartThatTheConfigsGeometryExcludesIsRefused) {
  // Found by putting each value at its range ends: with another geometry the simulated robot
  // started where no pose explained its drives, a fault that neither reset nor enable cleared.
  struct Case {
    std::string robot, from, to, expected;
  };
  const Case cases[] = {
      {"archi", "arm_length:         {value: 0.88", "arm_length:         {value: 0.5",
       "the simulated robot's start (the default; give --home): "},
      {"archi", "stroke:    {value: 0.9", "stroke:    {value: 0.01", "give --home"},
      {"dextar", "link_length: {value: 0.09", "link_length: {value: 0.06",
       "m is out of DexTAR's reach"}};
  int index = 100;
  for (const Case& c : cases) {
    std::string text = readWholeFile(defaultRobotConfig(c.robot).string());
    ASSERT_NE(text.find(c.from), std::string::npos) << c.from;
    text.replace(text.find(c.from), c.from.size(), c.to);
    const std::string file = scratch(c.robot + "-geometry.yaml");
    std::filesystem::remove(file);
    std::ofstream(file) << text;
    const std::string name =
        "cli-fuzz-" + std::to_string(::getpid()) + "-" + std::to_string(index++);
    const Outcome o = run(
        NACELLE_RT_PATH,
        {"--robot", c.robot, "--config", file, "--name", name, "--priority", "0", "--cpu", "-1"},
        std::chrono::seconds(3));
    ::shm_unlink(("/nacelle-" + name).c_str());
    EXPECT_EQ(o.code, 2) << c.to << ": " << o.err;
    EXPECT_NE(o.err.find(c.expected), std::string::npos) << o.err;
  }
}

/// Random command lines from each program's own words and hostile values.
std::vector<std::string> randomArgs(FuzzRng& rng,
                                    const std::vector<std::vector<std::string>>& verbs,
                                    const std::vector<std::string>& options) {
  static const std::vector<std::string> kValues = {"0",
                                                   "-1",
                                                   "1e308",
                                                   "nan",
                                                   "inf",
                                                   "-inf",
                                                   "5e-324",
                                                   "1e-322",
                                                   "abc",
                                                   "",
                                                   "1,2",
                                                   "1,2,3",
                                                   "1.35,-0.65,0",
                                                   "0,0.15",
                                                   "1,-0.5,90",
                                                   ",,,",
                                                   "--",
                                                   "-",
                                                   "\xB6\xFF",
                                                   "/dev/zero",
                                                   "/nonexistent",
                                                   "/tmp",
                                                   "9223372036854775808",
                                                   "0.4",
                                                   "2",
                                                   "min-inf",
                                                   "two-arm",
                                                   "quintic",
                                                   "archi",
                                                   "dextar",
                                                   std::string(5000, 'x')};
  std::vector<std::string> args = rng.pick(verbs);
  for (std::size_t n = rng.below(5); n > 0; --n) {
    args.push_back(rng.pick(options));
    if (rng.below(4) != 0) args.push_back(rng.pick(kValues));
  }
  if (rng.below(6) == 0)
    args.insert(args.begin() + static_cast<long>(rng.below(args.size() + 1)), rng.pick(kValues));
  return args;
}

TEST(CliFuzz, RandomCommandLinesEndSanely) {
  FuzzRng rng(0xC0FFEE);
  // nacelle-sim's commands, without the maps that take half a minute by design (issue 24,
  // item 7): a sample of random lines must fit the CI budget.
  const std::vector<std::vector<std::string>> sim_verbs = {{"kinematics"},
                                                           {"forward"},
                                                           {"distribute"},
                                                           {"run", "archi-paper"},
                                                           {"run", "move"},
                                                           {"run", "dextar-crossing"},
                                                           {"run", "program"},
                                                           {"check", "program"},
                                                           {"check"},
                                                           {},
                                                           {"run"},
                                                           {"--version"}};
  const std::vector<std::string> sim_options = {
      "--pose", "--q",     "--wrench",          "--preload", "--robot",    "--config", "--json",
      "--csv",  "--plots", "--duration",        "--profile", "--strategy", "--from",   "--limit",
      "--eta",  "--loop",  "--stiffness-scale", "--tracker", "--to",       "--help",   "-h"};
  for (int i = 0; i < 30; ++i) {
    std::vector<std::string> args = randomArgs(rng, sim_verbs, sim_options);
    // Outputs into the scratch folder, never into the source tree.
    for (std::size_t k = 0; k + 1 < args.size(); ++k)
      if (args[k] == "--csv" || args[k] == "--plots") args[k + 1] = ::testing::TempDir();
    expectSane(run(NACELLE_SIM_PATH, args), "nacelle-sim" + describe(args));
  }
  // nacelle-ctl against a machine that is not there: every command must say so and end.
  const std::string name = "cli-fuzz-none-" + std::to_string(::getpid());
  const std::vector<std::vector<std::string>> ctl_verbs = {{"status"},
                                                           {"enable"},
                                                           {"disable"},
                                                           {"reset"},
                                                           {"estop"},
                                                           {"move"},
                                                           {"jog"},
                                                           {"gains"},
                                                           {"preload"},
                                                           {"strategy"},
                                                           {"program", "check"},
                                                           {"program", "run"},
                                                           {"watch"},
                                                           {}};
  const std::vector<std::string> ctl_options = {"--pose", "--duration", "--axis",    "--velocity",
                                                "--time", "--json",     "--profile", "--help"};
  for (int i = 0; i < 10; ++i) {
    std::vector<std::string> args = randomArgs(rng, ctl_verbs, ctl_options);
    args.insert(args.begin(), {"--name", name});
    expectSane(run(NACELLE_CTL_PATH, args), "nacelle-ctl" + describe(args));
  }
}

}  // namespace
}  // namespace nacelle::config
