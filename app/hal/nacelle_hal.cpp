// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-hal: runs a .hal file in LinuxCNC's HAL with Nacelle's components (`nacelle`, and
// `nacelle_sim_robot` for a simulated robot), and keeps HAL up until SIGINT or SIGTERM. It does
// what rtapi_app needs (the components in LinuxCNC's module folder, a fallback uid as root, the
// $(NACELLE_*) variables the shipped .hal files use), waits until the segment /nacelle-NAME is
// up, says whether the HAL thread got real time, and on a signal stops the robot, then unloads
// HAL so that nothing is left: no rtapi_app, no segment, no HAL shared memory. It exits only
// once rtapi_app is gone. The machine watches it (NACELLE_HOST_PID): if nacelle-hal dies
// without unloading, the machine stops and switches the drives off on its own, and the next
// nacelle-hal (or `nacelle-hal --cleanup`) unloads the HAL it left.
#include <fcntl.h>
#include <pwd.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/command_line.hpp"
#include "licence.hpp"
#include "link/link_client.hpp"
#include "link/link_names.hpp"
#include "link/segment.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) {
  g_stop.store(true);
}

constexpr const char* kComponents[] = {"nacelle", "nacelle_sim_robot"};

int fail(const std::string& message) {
  std::fprintf(stderr, "nacelle-hal: %s\n", message.c_str());
  return 2;
}

/// Runs `program args...` with its output appended to `log`; returns its exit status.
int run(const std::vector<std::string>& argv, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // A file, never a pipe: the first halcmd starts rtapi_app, which keeps these for its life.
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int e = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (e != 0) return 127;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Live rtapi_app processes (zombies are not: in a container nobody may reap them).
std::vector<int> rtapiApps() {
  std::vector<int> pids;
  std::error_code error;
  for (const fs::directory_entry& e : fs::directory_iterator("/proc", error)) {
    const std::string pid = e.path().filename();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream comm(e.path() / "comm");
    std::string name;
    std::getline(comm, name);
    if (name == "rtapi_app" && nacelle::link::processAlive(std::stoi(pid)))
      pids.push_back(std::stoi(pid));
  }
  return pids;
}

/// The components where rtapi_app looks for them: an installed copy is used as it is; from a
/// build tree they are linked there (replacing an older link, never a file).
bool placeComponents(const fs::path& module_dir, const fs::path& build_dir, std::string& why) {
  for (const char* component : kComponents) {
    const fs::path target = module_dir / (std::string(component) + ".so");
    const fs::path built = build_dir / (std::string(component) + ".so");
    std::error_code error;
    const bool have_build = !build_dir.empty() && fs::is_regular_file(built, error);
    if (fs::is_symlink(target, error)) {
      if (!have_build || fs::read_symlink(target, error) == built) continue;
      fs::remove(target, error);
    } else if (fs::exists(target, error)) {
      continue;  // installed
    }
    if (!have_build) {
      why = target.string() +
            " is missing: install Nacelle's package, or run nacelle-hal from "
            "a build tree that built the HAL components";
      return false;
    }
    fs::create_symlink(built, target, error);
    if (error) {
      why = "cannot link " + built.string() + " into " + module_dir.string() + ": " +
            error.message() + " (rtapi_app loads modules only from there: run as root once)";
      return false;
    }
  }
  return true;
}

void printNew(const std::string& log, std::streamoff& seen) {
  std::ifstream in(log);
  in.seekg(seen);
  std::string line;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // a line still being written: the next look prints it whole
    seen += static_cast<std::streamoff>(line.size() + 1);
    // rtapi_app's note for every halcmd run as root says nothing an operator needs.
    if (line.rfind("Running with fallback_uid", 0) != 0)
      std::fprintf(stderr, "  hal: %s\n", line.c_str());
  }
}

/// Waits until process `pid` is gone (or a zombie); false after `timeout`.
bool waitGone(int pid, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (nacelle::link::processAlive(pid)) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

/// What HAL a nacelle-hal of `name` left: the rtapi_app pid whose machine's segment names a
/// host that is gone, 0 if none. `why` says what runs instead when it is not ours to clean.
int leftoverHal(const std::string& name, const std::vector<int>& running, std::string& why) {
  try {
    const nacelle::link::LinkMonitor monitor(name, nacelle::link::Access::kEmergency);
    const nacelle::link::SegmentHeader& h = monitor.header();
    const int rtapi = monitor.rtPid();
    if (std::find(running.begin(), running.end(), rtapi) == running.end()) {
      why = "HAL already runs (rtapi_app pid " + std::to_string(running.front()) +
            "), not with Nacelle's machine '" + name + "': stop it first";
      return 0;
    }
    if (h.host_pid > 0 && nacelle::link::processAlive(h.host_pid)) {
      why = "HAL already runs Nacelle's machine '" + name + "' under nacelle-hal pid " +
            std::to_string(h.host_pid) + ": stop that one first (kill " +
            std::to_string(h.host_pid) + ")";
      return 0;
    }
    return rtapi;
  } catch (const nacelle::link::LinkError&) {
    why = "HAL already runs (rtapi_app pid " + std::to_string(running.front()) +
          "), not with Nacelle's machine '" + name +
          "': LinuxCNC has one HAL per machine; stop it first";
    return 0;
  }
}

/// Unloads the HAL a dead nacelle-hal of `name` left (rtapi_app `pid`): the drives off first
/// (its machine did so when the host died; the disable word makes sure), then HAL's own
/// unload, then rtapi_app's end. False if rtapi_app would not go.
bool cleanUp(const std::string& name, int pid, const std::string& log) {
  std::fprintf(stderr,
               "nacelle-hal: cleaning up the HAL a dead nacelle-hal left as '%s' (rtapi_app pid "
               "%d; its log: %s)\n",
               name.c_str(), pid, log.c_str());
  try {
    nacelle::link::LinkMonitor monitor(name, nacelle::link::Access::kEmergency);
    monitor.requestDisable();
    const auto end = std::chrono::steady_clock::now() + 3s;
    while (std::chrono::steady_clock::now() < end) {
      const nacelle::link::Status s = monitor.status();
      if (s.state != nacelle::link::MachineState::kEnabled &&
          s.state != nacelle::link::MachineState::kMoving &&
          s.state != nacelle::link::MachineState::kStopping)
        break;
      std::this_thread::sleep_for(10ms);
    }
  } catch (const nacelle::link::LinkError& e) {
    std::fprintf(stderr, "nacelle-hal: its machine did not answer (%s)\n", e.what());
  }
  run({"halcmd", "stop"}, log);
  run({"halcmd", "unload", "all"}, log);
  run({"/usr/lib/linuxcnc/realtime", "stop"}, log);
  if (!waitGone(pid, 5s)) {
    // HAL's unload did not end it (halcmd reached another rtapi_app socket?): the drives are
    // off, so its end is no motion.
    ::kill(pid, SIGTERM);
    if (!waitGone(pid, 2s)) ::kill(pid, SIGKILL);
    if (!waitGone(pid, 2s)) return false;
    run({"/usr/lib/linuxcnc/realtime", "stop"}, log);
  }
  std::error_code error;
  fs::remove("/dev/shm/nacelle-" + name, error);
  fs::remove(std::getenv("RTAPI_FIFO_PATH"), error);
  return true;
}

/// What rtapi_app and the .hal file read from the environment; "" or why it cannot be set.
std::string setEnvironment(const std::string& name, const std::string& config_file) {
  // rtapi_app as root needs a user to fall back to, and a control socket that user may bind.
  if (::geteuid() == 0 && std::getenv("RTAPI_UID") == nullptr) {
    const passwd* nobody = ::getpwnam("nobody");
    if (nobody == nullptr) return "running as root needs RTAPI_UID (no user 'nobody')";
    setenv("RTAPI_UID", std::to_string(nobody->pw_uid).c_str(), 1);
  }
  const std::string fifo = "/tmp/nacelle-hal-" + name + ".rtapi_fifo";
  if (std::getenv("RTAPI_FIFO_PATH") == nullptr) setenv("RTAPI_FIFO_PATH", fifo.c_str(), 1);
  // Real time by default: rtapi_app then asks for SCHED_FIFO even on a kernel that is not
  // PREEMPT_RT, and falls back (with a note, reported below) where it cannot have it.
  if (std::getenv("LINUXCNC_FORCE_REALTIME") == nullptr) setenv("LINUXCNC_FORCE_REALTIME", "1", 1);
  setenv("NACELLE_NAME", name.c_str(), 1);
  std::error_code error;
  setenv("NACELLE_CONFIG", config_file.empty() ? "" : fs::absolute(config_file, error).c_str(), 1);
  setenv("NACELLE_OWNER", std::to_string(::getuid()).c_str(), 1);
  // The machine watches this process: if it dies without unloading HAL, the robot stops.
  setenv("NACELLE_HOST_PID", std::to_string(::getpid()).c_str(), 1);
  return {};
}

/// Unloads HAL, and returns only once rtapi_app is gone: a script that starts the next
/// nacelle-hal at once must not find this one's HAL still running.
void unloadHal(const std::string& log, std::streamoff& seen) {
  const std::vector<int> ours = rtapiApps();
  run({"halcmd", "stop"}, log);
  run({"halcmd", "unload", "all"}, log);
  run({"/usr/lib/linuxcnc/realtime", "stop"}, log);  // HAL's own shared memory, the socket
  for (const int pid : ours)
    if (!waitGone(pid, 5s))
      std::fprintf(stderr, "nacelle-hal: rtapi_app pid %d is still running after unloading\n", pid);
  std::error_code error;
  fs::remove(std::getenv("RTAPI_FIFO_PATH"), error);
  printNew(log, seen);
}

/// The segment's machine, once it is cycling; null after `timeout` s or a signal.
std::unique_ptr<nacelle::link::LinkMonitor> waitForMachine(const std::string& name,
                                                           double timeout) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (!g_stop.load() && std::chrono::steady_clock::now() < until) {
    try {
      auto monitor = std::make_unique<nacelle::link::LinkMonitor>(name);
      if (monitor->rtAlive()) return monitor;
    } catch (const nacelle::link::LinkError&) {
    }
    std::this_thread::sleep_for(20ms);
  }
  return nullptr;
}

/// Which robot runs, where, and whether its thread got real time.
void reportMachine(const nacelle::link::LinkMonitor& monitor, const std::string& name) {
  std::this_thread::sleep_for(100ms);  // the first cycles report what the thread obtained
  const nacelle::link::Status s = monitor.status();
  const bool fifo_sched = (s.rt_flags & nacelle::link::kRtFifo) != 0;
  std::fprintf(stderr, "nacelle-hal: %s runs as /nacelle-%s in HAL (rtapi_app pid %d): %s\n",
               monitor.robotName().c_str(), name.c_str(), monitor.header().rt_pid,
               fifo_sched ? ("real time: SCHED_FIFO " + std::to_string(s.rt_priority) +
                             (s.rt_cpu >= 0 ? ", CPU " + std::to_string(s.rt_cpu) : ""))
                                .c_str()
                          : "NOT REAL TIME: the HAL thread runs SCHED_OTHER (rtapi_app fell back "
                            "to POSIX non-realtime; see its note above)");
  std::fprintf(stderr,
               "nacelle-hal: halcmd from another shell needs RTAPI_FIFO_PATH=%s%s%s; Ctrl-C (or "
               "SIGTERM) stops the robot and unloads HAL\n",
               std::getenv("RTAPI_FIFO_PATH"), ::geteuid() == 0 ? " RTAPI_UID=" : "",
               ::geteuid() == 0 ? std::getenv("RTAPI_UID") : "");
}

/// A controlled stop before HAL goes: drives off through the machine, not by unloading it.
void disableDrives(const nacelle::link::LinkMonitor& monitor, const std::string& name) {
  try {
    if (monitor.status().state == nacelle::link::MachineState::kDisabled) return;
    nacelle::link::LinkClient client(name);
    nacelle::link::Command c{};
    c.type = nacelle::link::CommandType::kDisable;
    client.request(c, 500ms);
    const auto end = std::chrono::steady_clock::now() + 3s;
    while (std::chrono::steady_clock::now() < end &&
           monitor.status().state != nacelle::link::MachineState::kDisabled &&
           monitor.status().state != nacelle::link::MachineState::kFault &&
           monitor.status().state != nacelle::link::MachineState::kEstop)
      std::this_thread::sleep_for(10ms);
  } catch (const nacelle::link::LinkError& e) {
    std::fprintf(stderr, "nacelle-hal: no controlled stop (%s)\n", e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "nacelle-hal: runs a .hal file in LinuxCNC's HAL with Nacelle's components until SIGINT "
      "or SIGTERM"};
  app.set_version_flag("--version", "nacelle-hal " NACELLE_VERSION "\n" NACELLE_LICENCE_NOTICE);
  std::string name = "nacelle", config_file, hal_file;
  double timeout = 10.0;
  bool cleanup_only = false;
  app.add_option("--name", name, "Instance name: clients attach to /nacelle-NAME ($(NACELLE_NAME))")
      ->default_val("nacelle");
  app.add_option("--config", config_file,
                 "Robot configuration for the .hal file's $(NACELLE_CONFIG) (default: Nacelle's)");
  app.add_option("--timeout", timeout, "Seconds to wait for the machine to come up")
      ->default_val(10.0);
  app.add_flag("--cleanup", cleanup_only,
               "Only unload a HAL that a dead nacelle-hal of --name left running (drives off "
               "first), then exit");
  app.add_option("file", hal_file, "The .hal file (resources/hal/archi-sim.hal, ...)");
  if (const auto status = nacelle::app::parseCommandLine(app, argc, argv, "nacelle-hal"))
    return *status;
  try {
    nacelle::link::segmentPath(name);
  } catch (const nacelle::link::LinkError& e) {
    return fail(std::string("--name: ") + e.what());
  }
  std::error_code error;
  if (!cleanup_only && hal_file.empty()) return fail("file: a .hal file is required");
  if (!cleanup_only && !fs::is_regular_file(hal_file, error))
    return fail(hal_file + ": not a readable .hal file");
  if (!(timeout > 0.0 && timeout <= 600.0)) return fail("--timeout: expected 0 to 600 s");
  if (!config_file.empty() && !fs::is_regular_file(config_file, error))
    return fail("--config: " + config_file + " is not a file");
  if (const std::string why = setEnvironment(name, config_file); !why.empty()) return fail(why);
  const std::string log = "/tmp/nacelle-hal-" + name + ".log";

  // A HAL left by a dead nacelle-hal of this name is ours to clean up; any other is not.
  if (const std::vector<int> running = rtapiApps(); !running.empty()) {
    std::string why;
    const int leftover = leftoverHal(name, running, why);
    if (leftover == 0) return fail(why);
    if (!cleanUp(name, leftover, log)) return fail("the leftover rtapi_app would not end");
  } else if (cleanup_only) {
    std::fprintf(stderr, "nacelle-hal: no HAL runs: nothing to clean up\n");
  }
  if (cleanup_only) return 0;

  const fs::path module_dir = NACELLE_HAL_MODULE_DIR;
  std::string why;
  if (!placeComponents(module_dir, NACELLE_HAL_BUILD_DIR, why)) return fail(why);
  // The previous run's log is kept beside the new one: after a crash it says what happened.
  if (fs::exists(log, error)) fs::rename(log, log + ".previous", error);
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGHUP, &action, nullptr);

  std::streamoff seen = 0;
  const auto unload = [&] { unloadHal(log, seen); };
  std::fprintf(stderr, "nacelle-hal: starting %s (log %s)\n", hal_file.c_str(), log.c_str());
  if (const int status = run({"halcmd", "-f", hal_file}, log); status != 0) {
    printNew(log, seen);
    unload();
    return fail(hal_file + " failed (halcmd exit " + std::to_string(status) +
                "): see the lines above");
  }
  std::unique_ptr<nacelle::link::LinkMonitor> monitor = waitForMachine(name, timeout);
  printNew(log, seen);
  if (!monitor) {
    unload();
    return fail("no Nacelle machine came up as '" + name + "' within " + std::to_string(timeout) +
                " s: does " + hal_file + " loadrt nacelle name=$(NACELLE_NAME) and start?");
  }
  reportMachine(*monitor, name);
  while (!g_stop.load()) {
    std::this_thread::sleep_for(100ms);
    printNew(log, seen);
    if (rtapiApps().empty()) {
      std::fprintf(stderr, "nacelle-hal: rtapi_app is gone\n");
      break;
    }
  }
  disableDrives(*monitor, name);
  monitor.reset();
  unload();
  const bool left = fs::exists("/dev/shm/nacelle-" + name, error) || !rtapiApps().empty();
  std::fprintf(stderr, "nacelle-hal: HAL unloaded%s\n",
               left ? ", but something is left (see above)" : "");
  return left ? 1 : 0;
}
