// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A real nacelle-rt started for a test, under a name of its own, stopped with SIGTERM.

#include <fcntl.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <chrono>
#include <csignal>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "link/link_client.hpp"

extern char** environ;

namespace nacelle::testing {

inline std::string uniqueName(const std::string& what) {
  static int counter = 0;
  return "test-" + what + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

/// Starts `program args...`, stderr to `log`; returns the pid.
inline pid_t spawn(const std::string& program, const std::vector<std::string>& args,
                   const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

/// Exit status of `pid`, waiting up to `timeout`; -1 if it is still running, 128+n if killed.
inline int waitExit(pid_t pid, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return -1;
}

/// Waits until `rt` is in `state` (polling every millisecond), heartbeating `beat` meanwhile if
/// given (the client that owns a motion must, or the watchdog stops it).
inline bool waitState(const link::LinkMonitor& rt, link::MachineState state,
                      std::chrono::milliseconds timeout, link::LinkClient* beat = nullptr) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (beat) beat->heartbeat();
    if (rt.status().state == state) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return rt.status().state == state;
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class RtProcess {
 public:
  /// `program`: nacelle-rt, or a program built on its host with another robot registered.
  explicit RtProcess(std::string name, std::vector<std::string> extra = {},
                     const std::string& program = NACELLE_RT_PATH)
      : name_(std::move(name)), log_(::testing::TempDir() + name_ + ".log") {
    // It follows the test's life: a test process that crashes leaves no nacelle-rt behind.
    std::vector<std::string> args = {"--name", name_, "--parent-pid", std::to_string(::getpid())};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = spawn(program, args, log_);
  }

  /// Waits until a client can attach; false if the process died or took over 5 s.
  bool ready() {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (std::chrono::steady_clock::now() < end) {
      try {
        link::LinkClient probe(name_);
        // Ours, not another process that holds the name.
        if (probe.header().rt_pid == pid_ && probe.rtAlive()) return true;
      } catch (const link::LinkError&) {
      }
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  /// SIGTERM and the exit status (-1: did not exit within 5 s).
  int stop() {
    if (exited_) return exit_code_;
    ::kill(pid_, SIGTERM);
    exit_code_ = waitExit(pid_, std::chrono::seconds(5));
    if (exit_code_ < 0) {
      ::kill(pid_, SIGKILL);
      waitExit(pid_, std::chrono::seconds(5));
    }
    exited_ = true;
    return exit_code_;
  }

  /// Waits for it to end on its own: its exit status, -1 if it still runs after `timeout`.
  int wait(std::chrono::milliseconds timeout) {
    if (exited_) return exit_code_;
    exit_code_ = waitExit(pid_, timeout);
    exited_ = exit_code_ >= 0;
    return exit_code_;
  }

  void kill9() {
    ::kill(pid_, SIGKILL);
    exit_code_ = waitExit(pid_, std::chrono::seconds(5));
    exited_ = true;
  }

  ~RtProcess() {
    if (!exited_) stop();
    // Nothing left behind, also after a kill -9 or a failed test: its own segment goes with it
    // (not one of another process that holds the name).
    if (!keep_segment_ && segmentPid() == pid_) ::shm_unlink(("/nacelle-" + name_).c_str());
  }

  /// Leave the segment behind (a test of stale segments).
  void keepSegment() { keep_segment_ = true; }

  /// rt_pid of the segment at our name, 0 if none.
  std::int32_t segmentPid() const {
    const int fd = ::shm_open(("/nacelle-" + name_).c_str(), O_RDONLY, 0);
    if (fd < 0) return 0;
    std::int32_t pid = 0;
    void* memory = ::mmap(nullptr, sizeof(link::SegmentHeader), PROT_READ, MAP_SHARED, fd, 0);
    if (memory != MAP_FAILED) {
      pid = static_cast<const link::SegmentHeader*>(memory)->rt_pid;
      ::munmap(memory, sizeof(link::SegmentHeader));
    }
    ::close(fd);
    return pid;
  }

  const std::string& name() const { return name_; }
  std::string log() const { return readFile(log_); }
  pid_t pid() const { return pid_; }
  int exitCode() const { return exit_code_; }

 private:
  std::string name_, log_;
  pid_t pid_ = -1;
  bool exited_ = false;
  bool keep_segment_ = false;
  int exit_code_ = -1;
};

}  // namespace nacelle::testing
