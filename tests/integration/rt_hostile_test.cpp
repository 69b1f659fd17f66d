// SPDX-License-Identifier: GPL-3.0-or-later
// A real nacelle-rt under clients that behave badly: two random clients racing each other over
// thousands of commands (every call must return), and a process scribbling every region of the
// segment (nacelle-rt must stay up and safe, nacelle-ctl must never crash and must say what it
// saw).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <sys/mman.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstring>
#include <random>

#include "integration/ctl_run.hpp"
#include "integration/rt_process.hpp"
#include "link/command_names.hpp"
#include "support/commands.hpp"

namespace nacelle::testing {
namespace {

using link::CommandType;
using link::MachineState;
using namespace std::chrono_literals;

/// One client sending random valid commands for `seconds`; counts calls that did not return
/// (no reply within 2 s, a motion whose end never showed within its duration + 3 s).
struct RandomClient {
  RandomClient(const std::string& name, std::uint64_t seed) : client(name), random(seed) {}

  void run(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) step();
  }

  link::Command pick() {
    link::Command c{};
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    switch (random() % 10) {
      case 0:
        c.type = CommandType::kEnable;
        break;
      case 1:
        c.type = random() % 4 == 0 ? CommandType::kDisable : CommandType::kReset;
        break;
      case 2:
        c.type = CommandType::kAbort;
        break;
      case 3:
        c = link::settingsCommand({{"strategy", static_cast<double>(random() % 3)}});
        break;
      case 4:
        c = link::settingsCommand({{"preload", 50.0 * unit(random)}});
        break;
      case 5:
      case 6:
        c = moveTo(1.1 + 0.1 * unit(random), -0.55 - 0.05 * unit(random), 0.4 * unit(random),
                   0.05 + 0.15 * unit(random));
        break;
      case 7:
        c.type = CommandType::kJogStep;
        c.axis = static_cast<std::int32_t>(random() % 3);
        c.step = 0.01 * (unit(random) - 0.5);
        c.velocity = 0.05;
        break;
      default:
        c.type = CommandType::kJog;
        c.axis = static_cast<std::int32_t>(random() % 3);
        c.velocity = 0.05 * (unit(random) - 0.5);
        break;
    }
    return c;
  }

  void step() {
    const link::Command c = pick();
    const std::uint64_t id = client.send(c);
    const auto reply = client.waitReply(id, 2000ms);
    ++commands;
    if (!reply) {
      ++unanswered;
      return;
    }
    if (reply->status != link::ReplyStatus::kAccepted) return;
    const bool motion = c.type == CommandType::kMoveTo || c.type == CommandType::kJogStep ||
                        c.type == CommandType::kJog;
    if (!motion) return;
    ++motions;
    // A jog runs while refreshed: refresh it a few times, then release it.
    if (c.type == CommandType::kJog) {
      link::Command refresh = c;
      refresh.flags = link::kJogContinue;
      for (int i = 0; i < 3; ++i) {
        std::this_thread::sleep_for(30ms);
        const std::uint64_t r = client.send(refresh);
        if (!client.waitReply(r, 2000ms)) ++unanswered;
      }
      refresh.velocity = 0.0;
      const std::uint64_t r = client.send(refresh);
      if (!client.waitReply(r, 2000ms)) ++unanswered;
    }
    const auto give_up = std::chrono::steady_clock::now() + 3s +
                         std::chrono::duration<double>(c.duration + 1.875 * 0.01 / 0.05);
    while (true) {
      client.heartbeat();
      const auto ended = client.motionResult(client.status(), reply->command_id);
      if (ended && *ended != 0) break;
      if (std::chrono::steady_clock::now() > give_up) {
        ++hung;
        break;
      }
      std::this_thread::sleep_for(2ms);
    }
  }

  link::LinkClient client;
  std::mt19937_64 random;
  int commands = 0, motions = 0, unanswered = 0, hung = 0;
};

TEST(RtHostile, TwoRandomClientsRacingEachOtherAlwaysGetAnAnswer) {
  RtProcess rt(uniqueName("race"), {"--home", "1.1,-0.55,0.2"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  RandomClient a(rt.name(), 1), b(rt.name(), 2);
  std::thread other([&] { b.run(8.0); });
  a.run(8.0);
  other.join();
  EXPECT_GT(a.commands + b.commands, 1000);
  EXPECT_GT(a.motions + b.motions, 50);
  EXPECT_EQ(a.unanswered + b.unanswered, 0);
  EXPECT_EQ(a.hung + b.hung, 0) << "motions whose end a client never saw";
  EXPECT_TRUE(a.client.rtAlive());
}

/// Raw writes into a live segment, as a hostile process of the same user could make them.
class Scribbler {
 public:
  explicit Scribbler(const std::string& name) {
    fd_ = ::shm_open(("/nacelle-" + name).c_str(), O_RDWR, 0);
    if (fd_ < 0) return;
    memory_ = static_cast<unsigned char*>(
        ::mmap(nullptr, sizeof(link::Segment), PROT_READ | PROT_WRITE, MAP_SHARED, fd_, 0));
  }
  ~Scribbler() {
    if (memory_ != nullptr) ::munmap(memory_, sizeof(link::Segment));
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return memory_ != nullptr && memory_ != MAP_FAILED; }

  /// One 8-byte write of random bits at a random 8-byte-aligned place in [begin, end).
  void scribble(std::size_t begin, std::size_t end, std::mt19937_64& random) {
    const std::size_t words = (end - begin) / 8;
    const std::size_t at = begin + 8 * (random() % words);
    std::uint64_t value = random();
    if (random() % 3 == 0) value %= 1024;  // small numbers look like counts and indices
    std::memcpy(memory_ + at, &value, sizeof value);
  }

 private:
  int fd_ = -1;
  unsigned char* memory_ = nullptr;
};

TEST(RtHostile, ScribblingEveryRegionLeavesTheRtSafeAndTheClientsUncrashed) {
  RtProcess rt(uniqueName("scribble"), {"--home", "1.1,-0.55,0.2"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  Scribbler scribbler(rt.name());
  ASSERT_TRUE(scribbler.ok());
  const std::string watch_log = ::testing::TempDir() + rt.name() + "-watch.log";
  const pid_t watcher = spawn(
      NACELLE_CTL_PATH, {"--name", rt.name(), "--json", "watch", "--duration", "5"}, watch_log);
  const link::LinkMonitor monitor(rt.name());
  link::TelemetryReader telemetry = monitor.telemetry(true);
  using link::Segment;
  const struct Region {
    const char* what;
    std::size_t begin, end;
  } regions[] = {
      {"status", offsetof(Segment, status), offsetof(Segment, clients)},
      {"client slots", offsetof(Segment, clients), offsetof(Segment, telemetry)},
      {"telemetry", offsetof(Segment, telemetry), offsetof(Segment, events)},
      {"events", offsetof(Segment, events), sizeof(Segment)},
      {"channel table", offsetof(Segment, channels), offsetof(Segment, report_channels)},
      {"report table", offsetof(Segment, report_channels), offsetof(Segment, status)},
      {"header", 0, offsetof(Segment, channels)},
  };
  std::mt19937_64 random(20261216);
  int ctl_runs = 0, ctl_signals = 0;
  bool moved = false;
  for (const Region& region : regions) {
    const auto end = std::chrono::steady_clock::now() + 600ms;
    while (std::chrono::steady_clock::now() < end) {
      for (int i = 0; i < 50; ++i) scribbler.scribble(region.begin, region.end, random);
      link::TelemetrySample s;
      while (telemetry.next(s))
        moved = moved || s.state == static_cast<std::uint32_t>(MachineState::kMoving);
      std::this_thread::sleep_for(2ms);
    }
    // A client in the middle of it: it may refuse (corruption, a header in doubt), never crash.
    for (const char* command : {"status", "watch"}) {
      std::string err, out;
      std::vector<std::string> args = {"--name", rt.name(), "--json", command};
      if (std::string(command) == "watch") args.insert(args.end(), {"--duration", "0.2"});
      const int code = ctl(args, &err, &out);
      ++ctl_runs;
      ctl_signals += code >= 128;
      EXPECT_LE(code, 3) << region.what << ": nacelle-ctl " << command << " ended by a signal\n"
                         << err;
    }
  }
  EXPECT_FALSE(moved) << "nothing a scribbler wrote started a motion";
  // Quiet again: nacelle-rt is up, answers, and its e-stop works.
  std::this_thread::sleep_for(100ms);
  std::string err, out;
  int rt_status = 0;
  ASSERT_EQ(::waitpid(rt.pid(), &rt_status, WNOHANG), 0) << "nacelle-rt ended:\n" << rt.log();
  std::string status_err, status_out;
  EXPECT_EQ(ctl({"--name", rt.name(), "estop"}, &err, &out), 0)
      << err << (ctl({"--name", rt.name(), "--json", "status"}, &status_err, &status_out), "")
      << status_out << status_err
      << rt.log().substr(rt.log().size() > 3000 ? rt.log().size() - 3000 : 0);
  EXPECT_EQ(ctl({"--name", rt.name(), "status"}, &err, &out), 0) << err;
  EXPECT_NE(out.find("e-stop"), std::string::npos) << out;
  const int watched = waitExit(watcher, 10s);
  EXPECT_GE(watched, 0) << "the watch returned";
  EXPECT_LE(watched, 3) << "and was not killed by a signal: " << readFile(watch_log);
  EXPECT_EQ(ctl_signals, 0) << "of " << ctl_runs;
  // The channel table is the machine's again within a second of the last scribble (its event
  // may be lost with a scribbled event ring: what counts is the table).
  std::this_thread::sleep_for(1200ms);
  const std::vector<link::ChannelInfo> channels = monitor.channels();
  ASSERT_FALSE(channels.empty());
  EXPECT_EQ(channels.front().name, "q1");
  EXPECT_GE(link::channelIndex(channels, "F4"), 0);
  const std::vector<link::ChannelInfo> report = monitor.reportChannels();
  ASSERT_FALSE(report.empty());
  EXPECT_EQ(report.front().name, "two-arm_strategy");
  EXPECT_GE(link::channelIndex(report, "min-inf_peak"), 0);
  // What it saw is named: the header restored, the rings' scribbles counted.
  const std::string log = rt.log();
  EXPECT_NE(log.find("segment header overwritten"), std::string::npos) << log.substr(0, 3000);
  EXPECT_LT(std::count(log.begin(), log.end(), '\n'), 2000) << "the log stays readable";
}

}  // namespace
}  // namespace nacelle::testing
