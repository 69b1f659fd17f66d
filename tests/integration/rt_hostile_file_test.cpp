// SPDX-License-Identifier: GPL-3.0-or-later
// A real nacelle-rt whose segment's *file* is attacked by a process of the same user: truncated,
// removed, re-moded, its header and ring counts scribbled. Nothing may kill nacelle-rt or a
// client, let two nacelle-rt own one name, silence the log or keep an e-stop out.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <thread>

#include "integration/ctl_run.hpp"
#include "integration/rt_process.hpp"
#include "link/link_names.hpp"
#include "support/commands.hpp"

namespace nacelle::testing {
namespace {

using link::MachineState;
using namespace std::chrono_literals;

std::string segmentFile(const std::string& name) {
  return "/dev/shm/nacelle-" + name;
}

/// Counts the lines of `text` that hold `what`.
int countLines(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// The RT enabled and holding, through nacelle-ctl as an operator would.
void enable(const RtProcess& rt) {
  std::string err;
  ASSERT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
}

bool running(const RtProcess& rt) {
  int status = 0;
  return ::waitpid(rt.pid(), &status, WNOHANG) == 0;
}

/// A raw read-write mapping of the segment, as a hostile process of the same user makes it.
class RawSegment {
 public:
  explicit RawSegment(const std::string& name) {
    fd_ = ::shm_open(("/nacelle-" + name).c_str(), O_RDWR, 0);
    if (fd_ < 0) return;
    void* m = ::mmap(nullptr, sizeof(link::Segment), PROT_READ | PROT_WRITE, MAP_SHARED, fd_, 0);
    if (m != MAP_FAILED) memory_ = static_cast<link::Segment*>(m);
  }
  ~RawSegment() {
    if (memory_ != nullptr) ::munmap(memory_, sizeof(link::Segment));
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return memory_ != nullptr; }
  link::Segment& segment() { return *memory_; }
  /// One 8-byte word at `offset`.
  void write(std::size_t offset, std::uint64_t value) {
    std::memcpy(reinterpret_cast<char*>(memory_) + offset, &value, sizeof value);
  }

 private:
  int fd_ = -1;
  link::Segment* memory_ = nullptr;
};

/// A thread writing at `offset` of the segment every `every` until destroyed: `fixed` if not
/// zero, else a new pseudo-random word each time.
class Hammer {
 public:
  Hammer(const std::string& name, std::size_t offset, std::chrono::microseconds every,
         std::uint64_t fixed = 0)
      : raw_(name), thread_([this, offset, every, fixed] {
          std::uint64_t value = 0x5eed;
          while (!stop_.load()) {
            if (raw_.ok()) raw_.write(offset, fixed != 0 ? fixed : value++ * 0x9e3779b97f4a7c15ull);
            std::this_thread::sleep_for(every);
          }
        }) {}
  ~Hammer() {
    stop_.store(true);
    thread_.join();
  }

 private:
  RawSegment raw_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(RtHostileFile, TruncatingTheSegmentNeverKillsTheRtOrAWatchAndLatchesTheEstop) {
  for (const off_t size : {off_t{0}, off_t{4096}, off_t{sizeof(link::Segment) / 2}}) {
    RtProcess rt(uniqueName("truncate"), {"--home", "1.1,-0.55,0.2"});
    ASSERT_TRUE(rt.ready()) << rt.log();
    enable(rt);
    const std::string watch_log = ::testing::TempDir() + rt.name() + "-watch.log";
    const pid_t watcher =
        spawn(NACELLE_CTL_PATH, {"--name", rt.name(), "watch", "--duration", "1.5"}, watch_log);
    std::this_thread::sleep_for(300ms);
    ASSERT_EQ(::truncate(segmentFile(rt.name()).c_str(), size), 0) << std::strerror(errno);
    std::this_thread::sleep_for(300ms);
    ASSERT_TRUE(running(rt)) << "truncated to " << size << " bytes:\n" << rt.log();
    struct stat info {};
    ASSERT_EQ(::stat(segmentFile(rt.name()).c_str(), &info), 0);
    EXPECT_EQ(static_cast<std::size_t>(info.st_size), sizeof(link::Segment))
        << "nacelle-rt gave the file its size back";
    // The loss is an e-stop, named as such, and the machine is reachable again.
    const link::LinkMonitor monitor(rt.name());
    ASSERT_TRUE(waitState(monitor, MachineState::kEstop, 2s)) << rt.log();
    EXPECT_EQ(monitor.status().estop_source, link::EstopSource::kSegmentTruncated);
    std::string err, out;
    EXPECT_EQ(ctl({"--name", rt.name(), "status"}, &err, &out), 0) << err;
    EXPECT_NE(out.find("truncated"), std::string::npos) << out;
    const int watched = waitExit(watcher, 10s);
    EXPECT_GE(watched, 0) << "the watch returned";
    EXPECT_LT(watched, 128) << "truncated to " << size
                            << " bytes, the watch was killed: " << readFile(watch_log);
    EXPECT_NE(rt.log().find("the segment's file was truncated"), std::string::npos) << rt.log();
    EXPECT_EQ(rt.stop(), 0) << rt.log();
  }
}

TEST(RtHostileFile, AShrunkSegmentIsRefusedWithTheFilesSizeNotTheHeaders) {
  RtProcess rt(uniqueName("shrunk"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  ::kill(rt.pid(), SIGSTOP);  // it would give the file its size back at once
  const off_t half = sizeof(link::Segment) / 2;
  ASSERT_EQ(::truncate(segmentFile(rt.name()).c_str(), half), 0);
  std::string err;
  EXPECT_EQ(ctl({"--name", rt.name(), "status"}, &err), 2);
  // It said "has layout size 5945088, this program expects 5945088" (the header's size).
  EXPECT_NE(err.find("is " + std::to_string(half) + " bytes"), std::string::npos) << err;
  ::kill(rt.pid(), SIGCONT);
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(ctl({"--name", rt.name(), "status"}, &err), 0) << "whole again: " << err;
}

TEST(RtHostileFile, AZeroByteSegmentLeftBehindDoesNotBlockTheNextStart) {
  const std::string name = uniqueName("leftover");
  {
    RtProcess rt(name);
    ASSERT_TRUE(rt.ready()) << rt.log();
    rt.keepSegment();
    rt.kill9();
  }
  ASSERT_EQ(::truncate(segmentFile(name).c_str(), 0), 0);
  RtProcess next(name);
  EXPECT_TRUE(next.ready()) << next.log();
  EXPECT_NE(next.log().find("replaced a stale"), std::string::npos) << next.log();
}

TEST(RtHostileFile, ARemovedSegmentNeverLetsTwoRtsShareAName) {
  const std::string name = uniqueName("unlink");
  RtProcess a(name, {"--home", "1.1,-0.55,0.2"});
  ASSERT_TRUE(a.ready()) << a.log();
  enable(a);
  // Stopped, it cannot notice the loss: what follows happens while it still holds the name.
  ::kill(a.pid(), SIGSTOP);
  ASSERT_EQ(::shm_unlink(("/nacelle-" + name).c_str()), 0);
  // A second RT under the name is refused at once, naming the first.
  RtProcess b(name);
  EXPECT_FALSE(b.ready());
  EXPECT_EQ(b.exitCode(), 2) << b.log();
  EXPECT_NE(b.log().find("pid " + std::to_string(a.pid())), std::string::npos) << b.log();
  // A client is told what happened rather than "no nacelle-rt runs".
  std::string err;
  EXPECT_EQ(ctl({"--name", name, "status"}, &err), 2);
  EXPECT_NE(err.find("was removed"), std::string::npos) << err;
  // Somebody else's file at the path now. The first RT, unreachable, stops on its own, and
  // removes only what is its own.
  const int other = ::shm_open(("/nacelle-" + name).c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
  ASSERT_GE(other, 0);
  ::close(other);
  ::kill(a.pid(), SIGCONT);
  EXPECT_EQ(a.wait(5s), 0) << a.log();
  EXPECT_NE(a.log().find("was removed (or replaced) by another process"), std::string::npos)
      << a.log();
  struct stat info {};
  EXPECT_EQ(::stat(segmentFile(name).c_str(), &info), 0) << "the other file is still there";
  ::shm_unlink(("/nacelle-" + name).c_str());
  // And the name is free again.
  RtProcess c(name);
  EXPECT_TRUE(c.ready()) << c.log();
}

TEST(RtHostileFile, ACountOfTwoToTheSixtyThirdBlindsNoReaderAndLosesNoEstop) {
  RtProcess rt(uniqueName("count"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  // nacelle-rt writes each count again with its next record: the scribbler keeps at it.
  constexpr std::uint64_t kHalfOfTwoToThe64 = std::uint64_t{1} << 63;
  const Hammer events(rt.name(), offsetof(link::Segment, events), 50us, kHalfOfTwoToThe64);
  const Hammer samples_count(rt.name(), offsetof(link::Segment, telemetry), 50us,
                             kHalfOfTwoToThe64);
  const link::LinkMonitor monitor(rt.name());
  link::TelemetryReader telemetry = monitor.telemetry(true);
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t samples = 0;
  link::TelemetrySample s;
  for (int i = 0; i < 20; ++i) {
    std::string err;
    EXPECT_EQ(ctl({"--name", rt.name(), "estop"}, &err), 0) << err;
    EXPECT_EQ(ctl({"--name", rt.name(), "reset"}, &err), 0) << err;
    while (telemetry.next(s)) ++samples;
  }
  while (telemetry.next(s)) ++samples;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // 2 kHz: the reader saw (nearly) every sample, not one in twenty.
  EXPECT_GT(static_cast<double>(samples), 0.9 * 2000.0 * seconds) << samples << " in " << seconds;
  std::this_thread::sleep_for(200ms);
  const std::string log = rt.log();
  EXPECT_EQ(countLines(log, "E-STOP pressed by pid"), 20) << log;
  EXPECT_LE(countLines(log, "event log fell behind"), 3) << log;
}

TEST(RtHostileFile, TheEstopAndDisableGetThroughAScribbledMagicAndAWrongMode) {
  RtProcess rt(uniqueName("magic"), {"--home", "1.1,-0.55,0.2"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  enable(rt);
  {
    const Hammer magic(rt.name(), offsetof(link::SegmentHeader, magic), 20us);
    std::string err, out;
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(ctl({"--name", rt.name(), "estop"}, &err, &out), 0) << err;
      EXPECT_NE(out.find("E-STOP latched"), std::string::npos) << out << err;
    }
  }
  const link::LinkMonitor monitor(rt.name());
  EXPECT_EQ(monitor.status().state, MachineState::kEstop);
  std::string err;
  ASSERT_EQ(ctl({"--name", rt.name(), "reset"}, &err), 0) << err;
  enable(rt);
  ASSERT_EQ(::chmod(segmentFile(rt.name()).c_str(), 0666), 0);
  EXPECT_EQ(ctl({"--name", rt.name(), "disable"}, &err), 0) << err;
  EXPECT_NE(err.find("readable or writable by others"), std::string::npos)
      << "the doubt is said: " << err;
  EXPECT_EQ(monitor.status().state, MachineState::kDisabled);
  EXPECT_EQ(ctl({"--name", rt.name(), "estop"}, &err), 0) << err;
  EXPECT_EQ(monitor.status().state, MachineState::kEstop);
  // Readers and commanders still refuse it.
  EXPECT_EQ(ctl({"--name", rt.name(), "status"}, &err), 2);
}

TEST(RtHostileFile, AHeaderScribbledForSecondsLogsAFewLinesASecond) {
  RtProcess rt(uniqueName("flood"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  {
    const Hammer magic(rt.name(), offsetof(link::SegmentHeader, magic), 100us);
    std::this_thread::sleep_for(2s);
  }
  std::this_thread::sleep_for(1200ms);
  const std::string log = rt.log();
  const int lines = countLines(log, "segment header overwritten");
  EXPECT_GE(lines, 1) << log;
  // Ten a second and a summary a second, over about two seconds.
  EXPECT_LE(lines, 40) << "of " << std::count(log.begin(), log.end(), '\n') << " lines";
  EXPECT_NE(log.find("more like it"), std::string::npos) << log.substr(0, 2000);
}

TEST(RtHostileFile, AWordScribbledNowAndThenEndsNoWatchAndFailsNoStatus) {
  RtProcess rt(uniqueName("liveness"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  const std::string watch_log = ::testing::TempDir() + rt.name() + "-watch.log";
  std::string watch_out;
  const Hammer magic(rt.name(), offsetof(link::SegmentHeader, magic), 3ms);
  const Hammer heartbeat(rt.name(), offsetof(link::Segment, status) + 8 + 16, 3ms);
  const pid_t watcher =
      spawn(NACELLE_CTL_PATH, {"--name", rt.name(), "watch", "--duration", "2"}, watch_log);
  int failed = 0;
  std::string errors;
  for (int i = 0; i < 40; ++i) {
    std::string err;
    if (ctl({"--name", rt.name(), "status"}, &err) != 0) {
      ++failed;
      errors += err;
    }
  }
  EXPECT_EQ(failed, 0) << errors;
  EXPECT_EQ(waitExit(watcher, 10s), 0) << readFile(watch_log);
}

TEST(RtHostileFile, EightSimultaneousEstopsAllConfirm) {
  RtProcess rt(uniqueName("eight"), {"--home", "1.1,-0.55,0.2"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  for (int round = 0; round < 3; ++round) {
    enable(rt);
    std::vector<pid_t> presses;
    for (int i = 0; i < 8; ++i)
      presses.push_back(spawn(NACELLE_CTL_PATH, {"--name", rt.name(), "estop"},
                              ::testing::TempDir() + rt.name() + "-estop.log"));
    for (const pid_t p : presses) EXPECT_EQ(waitExit(p, 5s), 0) << "round " << round;
    std::string err;
    ASSERT_EQ(ctl({"--name", rt.name(), "reset"}, &err), 0) << err;
  }
}

}  // namespace
}  // namespace nacelle::testing
