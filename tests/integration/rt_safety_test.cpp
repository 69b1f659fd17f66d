// SPDX-License-Identifier: GPL-3.0-or-later
// The safety chain against a real nacelle-rt, in the conditions it must survive: every client
// slot taken and readers running, a frozen or dead-but-unreaped nacelle-rt, a squatted segment
// path, a frozen jogging client, an RT that dies under a watch, bad requests from nacelle-ctl.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "integration/ctl_run.hpp"
#include "integration/rt_process.hpp"
#include "link/command_names.hpp"
#include "support/commands.hpp"

namespace nacelle::testing {
namespace {

using link::CommandType;
using link::MachineState;
using namespace std::chrono_literals;

TEST(RtSafety, EstopGetsThroughWithEverySlotTakenAndReadersRunning) {
  RtProcess rt(uniqueName("slots"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  // Eight readers take no slot.
  std::vector<pid_t> watchers;
  for (int i = 0; i < 8; ++i)
    watchers.push_back(spawn(NACELLE_CTL_PATH, {"--name", rt.name(), "watch", "--duration", "6"},
                             ::testing::TempDir() + rt.name() + "-watch.log"));
  std::this_thread::sleep_for(300ms);
  // Every command slot taken by live clients; the first one moves the robot.
  std::vector<std::unique_ptr<link::LinkClient>> clients;
  for (std::uint32_t i = 0; i < link::kClientSlots; ++i)
    clients.push_back(std::make_unique<link::LinkClient>(rt.name()));
  try {
    link::LinkClient one_more(rt.name());
    FAIL() << "a ninth command client got a slot";
  } catch (const link::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("command slots"), std::string::npos) << e.what();
  }
  link::LinkClient& mover = *clients[0];
  mover.request(command(CommandType::kEnable));
  ASSERT_EQ(mover.request(moveTo(1.3, -0.6, 0.2, 3.0), 2000ms).status,
            link::ReplyStatus::kAccepted);
  ASSERT_TRUE(waitState(mover, MachineState::kMoving, 1000ms, &mover));
  // From a process that holds no slot.
  std::thread keep_alive([&] {
    for (int i = 0; i < 60; ++i) {
      mover.heartbeat();
      std::this_thread::sleep_for(10ms);
    }
  });
  std::string err, out;
  const int code = ctl({"--name", rt.name(), "estop"}, &err, &out);
  keep_alive.join();
  EXPECT_EQ(code, 0) << err;
  EXPECT_NE(out.find("E-STOP latched"), std::string::npos) << out << err;
  EXPECT_EQ(mover.status().state, MachineState::kEstop);
  // Latched, and shown as such.
  EXPECT_EQ(mover.request(command(CommandType::kEnable)).reason, link::RejectReason::kBadState);
  EXPECT_EQ(ctl({"--name", rt.name(), "status"}, &err, &out), 0) << err;
  EXPECT_NE(out.find("e-stop (latched by pid"), std::string::npos) << out;
  std::this_thread::sleep_for(100ms);
  EXPECT_NE(rt.log().find("E-STOP pressed by pid"), std::string::npos) << rt.log();
  for (const pid_t w : watchers) EXPECT_EQ(waitExit(w, 10s), 0) << "watchers saw every sample";
  // Reset leaves it; then Enable works.
  EXPECT_EQ(mover.request(command(CommandType::kReset)).status, link::ReplyStatus::kAccepted);
  EXPECT_TRUE(waitState(mover, MachineState::kDisabled, 500ms));
  EXPECT_EQ(mover.request(command(CommandType::kEnable)).status, link::ReplyStatus::kAccepted);
}

TEST(RtSafety, AFrozenRtIsReportedAsNotRespondingAndIsNotReplaced) {
  RtProcess rt(uniqueName("frozen"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  ::kill(rt.pid(), SIGSTOP);
  std::this_thread::sleep_for(1200ms);
  std::string err;
  EXPECT_EQ(ctl({"--name", rt.name(), "status"}, &err), 2);
  EXPECT_NE(err.find("not responding (last cycle"), std::string::npos) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 2);
  EXPECT_NE(err.find("not responding"), std::string::npos) << err;
  // A second nacelle-rt must not take over a robot whose RT may resume.
  RtProcess second(rt.name());
  EXPECT_FALSE(second.ready());
  EXPECT_EQ(second.exitCode(), 2);
  EXPECT_NE(second.log().find("is stopped"), std::string::npos) << second.log();
  ::kill(rt.pid(), SIGCONT);
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(ctl({"--name", rt.name(), "status"}, &err), 0) << err;
}

TEST(RtSafety, ADeadButUnreapedRtIsGoneAndItsNameIsFree) {
  const std::string name = uniqueName("zombie");
  const pid_t zombie =
      spawn(NACELLE_RT_PATH, {"--name", name}, ::testing::TempDir() + name + ".log");
  struct Reap {  // whatever fails below, nothing stays behind
    pid_t pid;
    std::string path;
    ~Reap() {
      ::kill(pid, SIGKILL);
      waitExit(pid, std::chrono::seconds(2));
      ::shm_unlink(path.c_str());
    }
  } reap{zombie, "/nacelle-" + name};
  {
    const auto end = std::chrono::steady_clock::now() + 5s;
    bool up = false;
    while (!up && std::chrono::steady_clock::now() < end) {
      try {
        up = link::LinkMonitor(name).rtAlive(1000ms);
      } catch (const link::LinkError&) {
      }
      std::this_thread::sleep_for(10ms);
    }
    ASSERT_TRUE(up);
  }
  ::kill(zombie, SIGKILL);  // not reaped yet: a zombie, and its segment stays
  std::this_thread::sleep_for(200ms);
  std::string err;
  EXPECT_EQ(ctl({"--name", name, "status"}, &err), 2);
  EXPECT_NE(err.find("not running"), std::string::npos) << err;
  RtProcess second(name);
  EXPECT_TRUE(second.ready()) << second.log();
  waitExit(zombie, 1s);
}

TEST(RtSafety, ASquattedSegmentPathIsRefusedAndLeftAlone) {
  const std::string name = uniqueName("squat");
  const std::string path = "/nacelle-" + name;
  // Not a Nacelle segment, of our own user.
  int fd = ::shm_open(path.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::write(fd, "not a segment", 13), 13);
  RtProcess rt(name);
  EXPECT_FALSE(rt.ready());
  EXPECT_EQ(rt.exitCode(), 2);
  EXPECT_NE(rt.log().find("not a Nacelle segment"), std::string::npos) << rt.log();
  EXPECT_GE(::shm_open(path.c_str(), O_RDONLY, 0), 0) << "never deleted";
  // Another user's file: only root can make one here.
  if (::geteuid() == 0) {
    ASSERT_EQ(::fchown(fd, 65534, 65534), 0);
    RtProcess rt2(name);
    EXPECT_FALSE(rt2.ready());
    EXPECT_NE(rt2.log().find("belongs to uid 65534"), std::string::npos) << rt2.log();
    EXPECT_GE(::shm_open(path.c_str(), O_RDONLY, 0), 0) << "never deleted";
  }
  ::close(fd);
  ::shm_unlink(path.c_str());
}

TEST(RtSafety, AJogStoppedByTheDeadManIsNotRestartedByAThawedClient) {
  RtProcess rt(uniqueName("thaw"), {"--home", "1.1,-0.55,0.5"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkMonitor monitor(rt.name());
  std::string err;
  ASSERT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
  const std::string log = ::testing::TempDir() + rt.name() + "-jog.log";
  const pid_t jog =
      spawn(NACELLE_CTL_PATH,
            {"--name", rt.name(), "jog", "--axis", "x", "--velocity", "0.05", "--time", "3"}, log);
  ASSERT_TRUE(waitState(monitor, MachineState::kMoving, 2000ms));
  std::this_thread::sleep_for(300ms);
  ::kill(jog, SIGSTOP);
  ASSERT_TRUE(waitState(monitor, MachineState::kEnabled, 1000ms)) << "dead-man stop";
  const double x = monitor.status().pose[0];
  ::kill(jog, SIGCONT);
  EXPECT_EQ(waitExit(jog, 5s), 1) << readFile(log);
  EXPECT_NE(readFile(log).find("dead-man"), std::string::npos) << readFile(log);
  EXPECT_NEAR(monitor.status().pose[0], x, 5e-4) << "it did not move again";
}

TEST(RtSafety, AJogToTheEndOfAStrokeStopsThereEnabled) {
  // Drive 4 is 49 mm from its soft limit: the jog, run to the end.
  RtProcess rt(uniqueName("stroke"), {"--home", "1.4,-0.6,0"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err, out;
  ASSERT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "jog", "--axis", "x", "--velocity", "0.05", "--time", "2"},
                &err, &out),
            1)
      << "it ended before its time: " << err << out;
  EXPECT_NE(err.find("stopped at a limit: drive 4"), std::string::npos) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "status"}, &err, &out), 0) << err;
  EXPECT_EQ(out.rfind("enabled (hold)", 0), 0u) << "still enabled, holding: " << out;
  EXPECT_EQ(ctl({"--name", rt.name(), "jog", "--axis", "x", "--velocity", "-0.05", "--time", "0.3"},
                &err, &out),
            0)
      << "and it jogs back: " << err << out;
}

TEST(RtSafety, AWatchEndsNonZeroWhenTheRtDies) {
  RtProcess rt(uniqueName("watchdie"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  const std::string log = ::testing::TempDir() + rt.name() + "-watch.log";
  const pid_t watch =
      spawn(NACELLE_CTL_PATH, {"--name", rt.name(), "watch", "--duration", "10"}, log);
  std::this_thread::sleep_for(500ms);
  rt.kill9();
  EXPECT_EQ(waitExit(watch, 5s), 2) << readFile(log);
  EXPECT_NE(readFile(log).find("died during the watch"), std::string::npos) << readFile(log);
}

TEST(RtSafety, CtlRefusesWhatWouldMoveTheRobotUnasked) {
  RtProcess rt(uniqueName("ctlbad"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err;
  ASSERT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "move", "--pose", "1.1,-0.55", "--duration", "1"}, &err), 2);
  EXPECT_NE(err.find("ARCHI needs X,Y,THETA"), std::string::npos) << err;
  for (const char* d : {"5e-324", "1e-9", "1e-4", "5e-4"}) {
    EXPECT_EQ(ctl({"--name", rt.name(), "move", "--pose", "1.0,-0.52,1.4", "--duration", d}, &err),
              1)
        << d;
    EXPECT_NE(err.find("rejected (out-of-range): move duration"), std::string::npos)
        << d << ": " << err;
  }
  EXPECT_EQ(
      ctl({"--name", rt.name(), "move", "--pose", "1.0,-0.52,1.4", "--duration", "0.002"}, &err),
      1);
  EXPECT_NE(err.find("rejected (limit)"), std::string::npos) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "preload", ""}, &err), 2);
  EXPECT_EQ(ctl({"--name", rt.name(), "--json", "status"}, &err), 0) << err;
}

TEST(RtSafety, AClientScribblingTheSegmentCannotDisableTheSafety) {
  RtProcess rt(uniqueName("scribble"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::SegmentClient raw(rt.name());  // what a same-user process can map and write
  link::Segment& seg = raw.segment();

  // An odd status sequence: busy for a cycle at most, never for ever.
  reinterpret_cast<std::atomic<std::uint64_t>*>(&seg.status)->store(12345);
  std::this_thread::sleep_for(20ms);
  link::LinkMonitor monitor(rt.name());
  EXPECT_NO_THROW(monitor.status());

  // Garbage ring indices in a free slot: the next client to claim it does not hang.
  for (link::ClientSlot& slot : seg.clients) {
    static_assert(sizeof(std::atomic<std::uint64_t>) == 8);
    auto* tail =
        reinterpret_cast<std::atomic<std::uint64_t>*>(reinterpret_cast<char*>(&slot.replies) + 64);
    tail->store(std::uint64_t{1} << 40);
  }
  const auto before = std::chrono::steady_clock::now();
  {
    link::LinkClient client(rt.name());
    EXPECT_LT(std::chrono::steady_clock::now() - before, 500ms);
  }

  // A scribbled header: nacelle-rt restores it, so clients can attach, and says so.
  seg.header.abi_version = 99;
  seg.header.magic.store(0);
  std::this_thread::sleep_for(50ms);
  EXPECT_NO_THROW(link::LinkClient{rt.name()});
  std::this_thread::sleep_for(100ms);
  EXPECT_NE(rt.log().find("segment header overwritten"), std::string::npos) << rt.log();
}

TEST(RtSafety, AReplyComesOnlyOnceTheStatusShowsWhatTheCommandDid) {
  // A client that acts on a reply (nacelle-ctl, a test, the console) must never read a status
  // from before its command: nor a setting, which is a channel of the newest telemetry sample.
  RtProcess rt(uniqueName("order"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkClient client(rt.name());
  link::Command preload = link::settingsCommand({{"preload", 0.0}});
  int stale = 0;
  for (int i = 1; i <= 300; ++i) {
    preload.settings[0].value = i;
    ASSERT_EQ(client.request(preload).status, link::ReplyStatus::kAccepted);
    if (client.latestValue("preload") != i) ++stale;
  }
  EXPECT_EQ(stale, 0) << "of 300 replies";
}

TEST(RtSafety, AStoppedMoveReportsWhereTheRobotCameToRest) {
  RtProcess rt(uniqueName("rest"), {"--home", "1.0,-0.52,1.4"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err, out;
  ASSERT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
  int code = -1;
  std::thread mover([&] {
    code = ctl({"--name", rt.name(), "move", "--pose", "1.3,-0.6,0.2", "--duration", "1.0"}, &err,
               &out);
  });
  const link::LinkMonitor monitor(rt.name());
  ASSERT_TRUE(waitState(monitor, MachineState::kMoving, 2s));
  std::this_thread::sleep_for(400ms);  // near its top speed: the stop has a way to go
  link::LinkClient aborter(rt.name());
  EXPECT_EQ(aborter.request(command(CommandType::kAbort)).status, link::ReplyStatus::kAccepted);
  mover.join();
  EXPECT_EQ(code, 1) << err;
  const link::Status rest = monitor.status();
  ASSERT_EQ(rest.state, MachineState::kEnabled);
  double x = 0, y = 0, theta = 0;
  ASSERT_EQ(std::sscanf(out.c_str(), "motion stopped at (%lf, %lf, %lf)", &x, &y, &theta), 3)
      << out;
  // Where it rests, not where the stop began (4.3 cm before it, at the paper's speed).
  EXPECT_NEAR(x, rest.pose[0], 2e-4);
  EXPECT_NEAR(y, rest.pose[1], 2e-4);
  EXPECT_NEAR(theta, rest.pose[2], 1e-3);
}

TEST(RtSafety, CommissioningModeFromTheConfigIsSaidAndLeftOnlyByTheOperator) {
  // A newly wired robot's config: it starts at 10 % of its limits.
  std::string text = readFile(std::string(NACELLE_SOURCE_DIR) + "/resources/robots/archi.yaml");
  const std::size_t at = text.find("  backend: sim\n");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 15, "  commissioning: {value: 0.1, unit: \"1\", source: assumed}\n");
  const std::string config =
      ::testing::TempDir() + "commissioning-" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(config) << text;
  RtProcess rt(uniqueName("commission"), {"--config", config});
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err, out;
  ASSERT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "status"}, &err, &out), 0) << err;
  EXPECT_NE(out.find("COMMISSIONING: 10 % of the force and speed limits"), std::string::npos)
      << out;
  EXPECT_EQ(ctl({"--name", rt.name(), "move", "--pose", "1.0,-0.52,1.4", "--duration", "1"}, &err),
            1);
  EXPECT_NE(err.find("commissioning mode"), std::string::npos) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "commissioning", "off"}, &err), 0) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "move", "--pose", "1.0,-0.52,1.4", "--duration", "1"}, &err),
            0)
      << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "commissioning", "maybe"}, &err), 2);
  std::filesystem::remove(config);
}

TEST(RtSafety, GlobalOptionsWorkAfterTheSubcommandToo) {
  RtProcess rt(uniqueName("options"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err, out;
  // The README's own forms: `status --json`, `--name` last (exit 2 "argument was not expected").
  EXPECT_EQ(ctl({"status", "--json", "--name", rt.name()}, &err, &out), 0) << err;
  EXPECT_EQ(out.rfind("{", 0), 0u) << out;
  EXPECT_NE(out.find("\"state\""), std::string::npos) << out;
  EXPECT_EQ(ctl({"--name", rt.name(), "watch", "--duration", "0.1", "--json"}, &err, &out), 0)
      << err;
  EXPECT_NE(out.find("\"samples\""), std::string::npos) << out;
  EXPECT_EQ(ctl({"status", "--nonsense"}, &err), 2) << "an unknown option is still refused";
}

TEST(RtRealtime, RealTimeByDefaultAndSaidEverywhere) {
  RtProcess rt(uniqueName("rtdefault"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::string err, out;
  ASSERT_EQ(ctl({"--name", rt.name(), "--json", "status"}, &err, &out), 0) << err;
  const link::Status s = link::LinkMonitor(rt.name()).status();
  link::TelemetrySample sample{};
  {
    link::LinkMonitor m(rt.name());
    link::TelemetryReader reader = m.telemetry(true);
    const auto end = std::chrono::steady_clock::now() + 1s;
    while (!reader.next(sample) && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(1ms);
  }
  if (::geteuid() == 0) {  // CI and the README's set-up run as root: everything is granted
    EXPECT_EQ(s.rt_flags, link::kRtAll) << rt.log();
    EXPECT_EQ(s.rt_priority, 80);
    EXPECT_EQ(s.rt_cpu, static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)) - 1) << "the last CPU";
    EXPECT_EQ(sample.rt_flags, link::kRtAll) << "in the telemetry too";
    EXPECT_NE(out.find("\"sched_fifo\":true"), std::string::npos) << out;
    ASSERT_EQ(ctl({"--name", rt.name(), "status"}, &err, &out), 0) << err;
    EXPECT_NE(out.find("real time: SCHED_FIFO 80, CPU"), std::string::npos) << out;
  }
  // Told not to: it runs, and says so loudly everywhere.
  RtProcess plain(uniqueName("rtplain"), {"--priority", "0", "--cpu", "-1"});
  ASSERT_TRUE(plain.ready()) << plain.log();
  ASSERT_EQ(ctl({"--name", plain.name(), "status"}, &err, &out), 0) << err;
  EXPECT_NE(out.find("NOT REAL TIME: no SCHED_FIFO; not pinned"), std::string::npos) << out;
  const link::Status p = link::LinkMonitor(plain.name()).status();
  EXPECT_EQ(p.rt_flags & (link::kRtFifo | link::kRtPinned), 0u);
  EXPECT_EQ(p.rt_cpu, -1);
  EXPECT_NE(plain.log().find("NOT REAL TIME"), std::string::npos) << plain.log();
}

}  // namespace
}  // namespace nacelle::testing
