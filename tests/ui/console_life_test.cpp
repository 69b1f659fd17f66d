// SPDX-License-Identifier: GPL-3.0-or-later
// A console-started nacelle-rt follows its console's life: the console ended by SIGTERM,
// SIGHUP or SIGINT does what Quit does (the RT stops, disables, exits 0, its segment removed);
// a console that dies without a word (SIGKILL) is noticed by its RT within 2 s. A console that
// only attached never ends the RT; one with no display says so and exits 2. Real processes: the
// nacelle program offscreen, its nacelle-rt.
#include <gtest/gtest.h>

#include <unistd.h>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <optional>
#include <utility>

#include "integration/rt_process.hpp"
#include "support/commands.hpp"

namespace nacelle::testing {
namespace {

using namespace std::chrono_literals;

struct Console {
  pid_t pid = -1;
  std::string name, log;
  Console() = default;
  Console(const Console&) = delete;
  Console(Console&& other) noexcept
      : pid(std::exchange(other.pid, -1)), name(std::move(other.name)), log(std::move(other.log)) {}
  /// A test that fails half-way leaves nothing running: the console goes, its RT follows it.
  ~Console() {
    int status = 0;
    if (pid > 0 && ::waitpid(pid, &status, WNOHANG) == 0) {
      ::kill(pid, SIGKILL);
      waitExit(pid, 5s);
    }
  }
};

/// Starts the console offscreen; waits until the nacelle-rt it started runs; enables it.
Console startConsole(const std::string& what, std::vector<std::string> extra = {}) {
  Console c;
  c.name = uniqueName(what);
  c.log = ::testing::TempDir() + c.name + "-console.log";
  ::setenv("QT_QPA_PLATFORM", "offscreen", 1);
  std::vector<std::string> args = {"--name", c.name};
  args.insert(args.end(), extra.begin(), extra.end());
  c.pid = spawn(NACELLE_GUI_PATH, args, c.log);
  return c;
}

/// pid of the nacelle-rt at `name` once it runs and answers, else 0 after 10 s.
std::int32_t waitRt(const std::string& name) {
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < end) {
    try {
      link::LinkMonitor m(name);
      if (m.rtAlive(1000ms)) return m.header().rt_pid;
    } catch (const link::LinkError&) {
    }
    std::this_thread::sleep_for(20ms);
  }
  return 0;
}

bool segmentExists(const std::string& name) {
  const int fd = ::shm_open(("/nacelle-" + name).c_str(), O_RDONLY, 0);
  if (fd >= 0) ::close(fd);
  return fd >= 0;
}

/// Waits until the process is gone (a zombie counts as gone) and the segment removed.
bool waitGone(std::int32_t rt_pid, const std::string& name, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (!link::processAlive(rt_pid) && !segmentExists(name)) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

void enable(const std::string& name) {
  link::LinkClient client(name);
  ASSERT_EQ(client.request(command(link::CommandType::kEnable)).status,
            link::ReplyStatus::kAccepted);
  ASSERT_EQ(client.status().state, link::MachineState::kEnabled);
}

class ConsoleSignal : public ::testing::TestWithParam<int> {};

TEST_P(ConsoleSignal, EndsTheConsoleAndTheRtItStarted) {
  const int signal = GetParam();
  Console c = startConsole("life");
  const std::int32_t rt = waitRt(c.name);
  ASSERT_GT(rt, 0) << readFile(c.log);
  enable(c.name);
  ::kill(c.pid, signal);
  const int code = waitExit(c.pid, 10s);
  if (code >= 0) c.pid = -1;  // reaped
  if (signal == SIGKILL) {
    EXPECT_EQ(code, 128 + SIGKILL);
  } else {
    EXPECT_EQ(code, 0) << "as Quit does: " << readFile(c.log);
  }
  // SIGKILL: noticed within 2 s, then a controlled stop of a robot at rest.
  EXPECT_TRUE(waitGone(rt, c.name, 3s)) << readFile(c.log);
  if (signal == SIGKILL) {
    EXPECT_NE(readFile(c.log).find("is gone: stopping"), std::string::npos) << readFile(c.log);
  }
  EXPECT_NE(readFile(c.log).find("state stopping -> disabled"), std::string::npos)
      << "a controlled stop that disabled the drives: " << readFile(c.log);
  if (link::processAlive(rt)) ::kill(rt, SIGKILL);
  ::shm_unlink(("/nacelle-" + c.name).c_str());
}

INSTANTIATE_TEST_SUITE_P(Signals, ConsoleSignal,
                         ::testing::Values(SIGTERM, SIGHUP, SIGINT, SIGKILL),
                         [](const ::testing::TestParamInfo<int>& signal) {
                           switch (signal.param) {
                             case SIGTERM:
                               return std::string("Sigterm");
                             case SIGHUP:
                               return std::string("Sighup");
                             case SIGINT:
                               return std::string("Sigint");
                             default:
                               return std::string("Sigkill");
                           }
                         });

TEST(ConsoleLife, TheConsoleStartsItsRtAsToldAndRealTimeByDefault) {
  Console told = startConsole("told", {"--rt-priority", "0", "--rt-cpu", "-1"});
  ASSERT_GT(waitRt(told.name), 0) << readFile(told.log);
  const link::Status plain = link::LinkMonitor(told.name).status();
  EXPECT_EQ(plain.rt_flags & (link::kRtFifo | link::kRtPinned), 0u);
  if (::geteuid() == 0) {  // only root gets SCHED_FIFO here
    Console standard = startConsole("default");
    ASSERT_GT(waitRt(standard.name), 0) << readFile(standard.log);
    const link::Status s = link::LinkMonitor(standard.name).status();
    EXPECT_EQ(s.rt_flags, link::kRtAll);
    EXPECT_EQ(s.rt_priority, 80);
  }
}

/// The CPUs thread `tid` of process `pid` may run on, as /proc lists them ("0", "0-1").
std::string allowedCpus(pid_t pid, const std::string& tid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/task/" + tid + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("Cpus_allowed_list:", 0) == 0)
      return line.substr(line.find_first_not_of(" \t", 18));
  return {};
}

TEST(ConsoleLife, TheConsoleAndItsRtsOtherThreadsStayOffTheRtLoopsCpu) {
  const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
  if (cpus < 2) GTEST_SKIP() << "one CPU: nothing to keep apart";
  Console c = startConsole("cpus", {"--rt-priority", "0"});
  const std::int32_t rt_pid = waitRt(c.name);
  ASSERT_GT(rt_pid, 0) << readFile(c.log);
  const link::Status s = link::LinkMonitor(c.name).status();
  ASSERT_TRUE(s.rt_flags & link::kRtPinned);
  const std::string rt_cpu = std::to_string(s.rt_cpu);
  ASSERT_EQ(rt_cpu, std::to_string(cpus - 1)) << "nacelle-rt's default: the last CPU";
  // The console's own thread, and every nacelle-rt thread but the loop, never on that CPU
  // (2 CPUs here: "0"); the loop alone on it.
  const std::string others = cpus == 2 ? "0" : "0-" + std::to_string(cpus - 2);
  EXPECT_EQ(allowedCpus(c.pid, std::to_string(c.pid)), others);
  int on_rt_cpu = 0;
  for (const auto& task :
       std::filesystem::directory_iterator("/proc/" + std::to_string(rt_pid) + "/task")) {
    const std::string allowed = allowedCpus(rt_pid, task.path().filename());
    if (allowed == rt_cpu)
      ++on_rt_cpu;
    else
      EXPECT_EQ(allowed, others) << "nacelle-rt thread " << task.path().filename();
  }
  EXPECT_EQ(on_rt_cpu, 1) << "the loop";
  EXPECT_NE(readFile(c.log).find("console kept off CPU " + rt_cpu), std::string::npos)
      << readFile(c.log);
}

/// Runs the console with the display variables of `display` (name, value; an empty value
/// unsets it) and the rest of this environment; its exit code and what it wrote on stderr.
std::pair<int, std::string> runWithDisplay(
    const std::vector<std::pair<const char*, const char*>>& display) {
  std::vector<std::pair<std::string, std::optional<std::string>>> saved;
  for (const auto& [name, value] : display) {
    const char* was = ::getenv(name);
    saved.emplace_back(name, was != nullptr ? std::optional<std::string>(was) : std::nullopt);
    if (*value == '\0')
      ::unsetenv(name);
    else
      ::setenv(name, value, 1);
  }
  const std::string name = uniqueName("nodisplay");
  const std::string log = ::testing::TempDir() + name + "-console.log";
  Console c;
  c.pid = spawn(NACELLE_GUI_PATH, {"--name", name}, log);
  for (const auto& [variable, value] : saved)
    if (value)
      ::setenv(variable.c_str(), value->c_str(), 1);
    else
      ::unsetenv(variable.c_str());
  const int code = waitExit(c.pid, 10s);
  if (code >= 0) c.pid = -1;
  return {code, readFile(log)};
}

TEST(ConsoleLife, WithoutADisplayItSaysWhatIsMissingAndExits2) {
  // No display at all: said before Qt is asked (which aborted, 134, "Reinstalling the
  // application may fix this problem").
  const auto [code, said] =
      runWithDisplay({{"DISPLAY", ""}, {"WAYLAND_DISPLAY", ""}, {"QT_QPA_PLATFORM", ""}});
  EXPECT_EQ(code, 2) << said;
  EXPECT_NE(said.find("no display"), std::string::npos) << said;
  EXPECT_NE(said.find("xvfb-run -a nacelle"), std::string::npos) << said;
  EXPECT_NE(said.find("QT_QPA_PLATFORM=offscreen"), std::string::npos) << said;
  EXPECT_EQ(said.find("Reinstalling"), std::string::npos) << said;
  // A display named that is not there: Qt's platform plugin fails, and says so the same way.
  const auto [gone_code, gone_said] =
      runWithDisplay({{"DISPLAY", ":4097"}, {"WAYLAND_DISPLAY", ""}, {"QT_QPA_PLATFORM", ""}});
  EXPECT_EQ(gone_code, 2) << gone_said;
  EXPECT_NE(gone_said.find(":4097"), std::string::npos) << gone_said;
  EXPECT_NE(gone_said.find("xvfb-run -a nacelle"), std::string::npos) << gone_said;
  EXPECT_EQ(gone_said.find("Reinstalling"), std::string::npos) << gone_said;
}

TEST(ConsoleLife, AnAttachedConsoleKilledLeavesItsRtRunningAndEnabled) {
  RtProcess rt(uniqueName("attached"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  enable(rt.name());
  ::setenv("QT_QPA_PLATFORM", "offscreen", 1);
  const std::string log = ::testing::TempDir() + rt.name() + "-console.log";
  Console console;
  console.pid = spawn(NACELLE_GUI_PATH, {"--name", rt.name(), "--attach"}, log);
  std::this_thread::sleep_for(1500ms);
  ::kill(console.pid, SIGKILL);
  if (waitExit(console.pid, 5s) >= 0) console.pid = -1;
  std::this_thread::sleep_for(2500ms);
  link::LinkMonitor m(rt.name());
  EXPECT_TRUE(m.rtAlive(1000ms));
  EXPECT_EQ(m.status().state, link::MachineState::kEnabled) << "holding, as before";
  EXPECT_EQ(rt.stop(), 0) << rt.log();
}

}  // namespace
}  // namespace nacelle::testing
