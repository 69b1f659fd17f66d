// SPDX-License-Identifier: GPL-3.0-or-later
// Clients against a real nacelle-rt: every call returns, whatever other clients do; frozen
// processes cannot lock operators out; a flood of bad commands neither fills the log nor
// pushes an e-stop out of it.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <memory>

#include "integration/ctl_run.hpp"
#include "integration/rt_process.hpp"
#include "link/command_names.hpp"
#include "support/commands.hpp"

namespace nacelle::testing {
namespace {

using link::CommandType;
using link::MachineState;
using namespace std::chrono_literals;

int countOf(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The soak's hang: `nacelle-ctl move` waited to see the machine's latest motion id be its own,
// and another client's jog, started the moment the move ended, overwrote it for good.
TEST(RtClients, AMoveReturnsWhenAnotherClientStartsAMotionTheMomentItEnds) {
  RtProcess rt(uniqueName("race"), {"--home", "1.1,-0.55,0.5"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkClient other(rt.name());
  ASSERT_EQ(other.request(command(CommandType::kEnable)).status, link::ReplyStatus::kAccepted);
  for (int round = 0; round < 3; ++round) {
    const std::string log = ::testing::TempDir() + rt.name() + "-move.log";
    const char* pose = round % 2 == 0 ? "1.15,-0.55,0.5" : "1.1,-0.55,0.5";
    const pid_t mover = spawn(
        NACELLE_CTL_PATH, {"--name", rt.name(), "move", "--pose", pose, "--duration", "0.3"}, log);
    // Wait for its move, then jog the moment it ends (within a cycle or two).
    ASSERT_TRUE(waitState(other, MachineState::kMoving, 3000ms, &other)) << readFile(log);
    ASSERT_TRUE(waitState(other, MachineState::kEnabled, 3000ms, &other)) << readFile(log);
    link::Command jog = command(CommandType::kJog);
    jog.axis = 0;
    jog.velocity = 0.02;
    ASSERT_EQ(other.request(jog).status, link::ReplyStatus::kAccepted) << round;
    int code = -1;
    const auto end = std::chrono::steady_clock::now() + 5s;
    while (code < 0 && std::chrono::steady_clock::now() < end) {
      jog.flags = link::kJogContinue;
      other.request(jog);  // keep the jog (and its overwriting motion id) alive
      code = waitExit(mover, 20ms);
    }
    if (code < 0) ::kill(mover, SIGKILL);
    EXPECT_EQ(code, 0) << "round " << round
                       << ": nacelle-ctl move did not return: " << readFile(log);
    EXPECT_TRUE(waitState(other, MachineState::kEnabled, 2000ms, &other));
  }
}

/// Children that each claim a command slot and then stop themselves (SIGSTOP), as a frozen
/// client would: alive, holding a slot, silent.
struct FrozenClients {
  FrozenClients(const std::string& name, int count) {
    for (int i = 0; i < count; ++i) {
      int ready[2];
      EXPECT_EQ(::pipe(ready), 0);
      const pid_t pid = ::fork();
      if (pid == 0) {
        ::close(ready[0]);
        try {
          link::LinkClient client(name);
          const char ok = 1;
          (void)!::write(ready[1], &ok, 1);
          ::raise(SIGSTOP);
        } catch (...) {
        }
        ::_exit(0);
      }
      ::close(ready[1]);
      char ok = 0;
      EXPECT_EQ(::read(ready[0], &ok, 1), 1) << "child " << i << " got no slot";
      ::close(ready[0]);
      pids.push_back(pid);
    }
  }
  ~FrozenClients() {
    for (const pid_t p : pids) {
      ::kill(p, SIGKILL);
      ::waitpid(p, nullptr, 0);
    }
  }
  std::vector<pid_t> pids;
};

TEST(RtClients, EightFrozenClientsLockNobodyOut) {
  RtProcess rt(uniqueName("frozen"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  {
    link::LinkClient first(rt.name());
    ASSERT_EQ(first.request(command(CommandType::kEnable)).status, link::ReplyStatus::kAccepted);
  }
  FrozenClients frozen(rt.name(), static_cast<int>(link::kClientSlots));
  const link::LinkMonitor monitor(rt.name());
  ASSERT_EQ(monitor.status().state, MachineState::kEnabled);
  // Disable needs no slot: at once.
  std::string err, out;
  EXPECT_EQ(ctl({"--name", rt.name(), "disable"}, &err, &out), 0) << err;
  EXPECT_NE(out.find("drives off"), std::string::npos) << out;
  EXPECT_EQ(monitor.status().state, MachineState::kDisabled);
  // The frozen slots are still fresh: a command client is refused, saying why.
  EXPECT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 2) << err;
  EXPECT_NE(err.find("command slots"), std::string::npos) << err;
  // Silent for over 5 s: their slots are taken over, and the thawed owner is told it lost it.
  std::this_thread::sleep_for(5200ms);
  EXPECT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
  EXPECT_EQ(monitor.status().state, MachineState::kEnabled);
  EXPECT_EQ(ctl({"--name", rt.name(), "estop"}, &err), 0) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "reset"}, &err), 0) << err;
  EXPECT_EQ(monitor.status().state, MachineState::kDisabled);
}

TEST(RtClients, SettingsChangeByNameTogetherOrNotAtAll) {
  // nacelle-ctl set names any robot's settings; nacelle-rt checks them against the channels
  // its robot declared, and applies a command's settings all or none.
  RtProcess rt(uniqueName("settings"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  const link::LinkMonitor monitor(rt.name());
  std::string err, out;
  EXPECT_EQ(ctl({"--name", rt.name(), "set", "strategy=2", "preload=40"}, &err), 0) << err;
  EXPECT_EQ(monitor.latestValue("strategy"), 2.0);
  EXPECT_EQ(monitor.latestValue("preload"), 40.0);
  // A preload beyond the limit refuses the strategy beside it too.
  EXPECT_NE(ctl({"--name", rt.name(), "set", "strategy=0", "preload=9999"}, &err), 0);
  EXPECT_NE(err.find("preload 9999.0 N beyond"), std::string::npos) << err;
  EXPECT_EQ(monitor.latestValue("strategy"), 2.0) << "a refused command changes nothing";
  EXPECT_EQ(monitor.latestValue("preload"), 40.0);
  // Another robot's setting, a preset ARCHI lacks: refused by the robot, which says what it has.
  EXPECT_NE(ctl({"--name", rt.name(), "set", "eta1=1"}, &err), 0);
  EXPECT_NE(err.find("this robot (archi) has no setting 'eta1'"), std::string::npos) << err;
  ASSERT_EQ(ctl({"--name", rt.name(), "enable"}, &err), 0) << err;
  EXPECT_NE(ctl({"--name", rt.name(), "preset", "dextar-crossing"}, &err), 0);
  EXPECT_NE(err.find("ARCHI has archi-paper and archi-paper-return"), std::string::npos) << err;
  // What nacelle-ctl can tell without asking: bad input, exit 2.
  EXPECT_EQ(ctl({"--name", rt.name(), "set", "preload"}, &err), 2);
  EXPECT_NE(err.find("expected NAME=VALUE"), std::string::npos) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "set", "preload=abc"}, &err), 2) << err;
  EXPECT_EQ(ctl({"--name", rt.name(), "set", "a=1", "b=2", "c=3", "d=4", "e=5"}, &err), 2) << err;
  EXPECT_EQ(monitor.latestValue("preload"), 40.0);
}

TEST(RtClients, AClientWhoseSlotWasTakenOverIsToldAndNeverSpeaksForTheNewOwner) {
  RtProcess rt(uniqueName("reclaim"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  std::vector<std::unique_ptr<link::LinkClient>> clients;
  for (std::uint32_t i = 0; i < link::kClientSlots; ++i)
    clients.push_back(std::make_unique<link::LinkClient>(rt.name()));
  // All but the first keep beating; the first falls silent.
  std::atomic<bool> done{false};
  std::thread beat([&] {
    while (!done.load()) {
      for (std::size_t i = 1; i < clients.size(); ++i) clients[i]->heartbeat();
      std::this_thread::sleep_for(20ms);
    }
  });
  std::this_thread::sleep_for(5200ms);
  link::LinkClient newcomer(rt.name());
  done = true;
  beat.join();
  EXPECT_EQ(newcomer.slot(), clients[0]->slot());
  EXPECT_FALSE(clients[0]->ownsSlot());
  EXPECT_FALSE(clients[0]->heartbeat());
  try {
    clients[0]->send(command(CommandType::kEnable));
    FAIL() << "a client whose slot was taken over could still send";
  } catch (const link::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("given to another client"), std::string::npos) << e.what();
  }
  // Its end does not free the newcomer's slot.
  clients[0].reset();
  EXPECT_TRUE(newcomer.ownsSlot());
  EXPECT_EQ(newcomer.request(command(CommandType::kEnable)).status, link::ReplyStatus::kAccepted);
}

TEST(RtClients, TheDisableWordStopsAMoveThenTurnsTheDrivesOff) {
  RtProcess rt(uniqueName("disable"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkClient mover(rt.name());
  mover.request(command(CommandType::kEnable));
  const link::Reply r = mover.request(moveTo(1.3, -0.6, 0.2, 3.0), 2000ms);
  ASSERT_EQ(r.status, link::ReplyStatus::kAccepted) << r.text;
  ASSERT_TRUE(waitState(mover, MachineState::kMoving, 1000ms, &mover));
  // Mid-move, at speed: the stop takes a while.
  for (int i = 0; i < 60; ++i) {
    mover.heartbeat();
    std::this_thread::sleep_for(20ms);
  }
  link::LinkMonitor(rt.name(), link::Access::kReadWrite).requestDisable();
  ASSERT_TRUE(waitState(mover, MachineState::kStopping, 200ms, &mover));
  EXPECT_TRUE(waitState(mover, MachineState::kDisabled, 2000ms, &mover));
  EXPECT_EQ(mover.motionResult(mover.status(), r.command_id), 2u) << "stopped, for its waiter";
}

TEST(RtClients, AFloodOfBadCommandsNeitherFloodsTheLogNorHidesAnEstop) {
  RtProcess rt(uniqueName("flood"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkClient client(rt.name());
  link::LinkMonitor estop(rt.name(), link::Access::kReadWrite);
  link::EventReader events = client.events(true);
  const link::Command bad = link::settingsCommand({{"preload", -1e9}});  // rejected, every time
  int sent = 0, presses = 0;
  const auto end = std::chrono::steady_clock::now() + 2s;
  for (int round = 1; std::chrono::steady_clock::now() < end; ++round) {
    // As fast as nacelle-rt takes them (4 a cycle a client), its replies left unread.
    for (int i = 0; i < 6; ++i, ++sent) {
      try {
        client.send(bad);
      } catch (const link::LinkError&) {  // ring full for a moment
      }
    }
    while (client.waitReply(0, 0ms)) {
    }
    if (round % 200 == 0) {
      // An e-stop, then a reset, in the middle of the flood.
      estop.requestEstop();
      ++presses;
      std::this_thread::sleep_for(5ms);
      // The ring may still be full of the flood on a loaded machine: the reset waits its turn.
      for (int attempt = 0; attempt < 200; ++attempt) {
        try {
          client.send(command(CommandType::kReset));
          break;
        } catch (const link::LinkError&) {
          std::this_thread::sleep_for(1ms);
        }
      }
    }
    std::this_thread::sleep_for(1ms);
  }
  std::this_thread::sleep_for(1500ms);  // the last summary, and the log thread's turn
  std::vector<std::string> texts;
  link::Event e;
  while (events.next(e)) texts.emplace_back(e.text);
  EXPECT_EQ(events.missed(), 0u) << "the flood pushed events out of the ring";
  int pressed = 0, summaries = 0, rejections = 0;
  for (const auto& t : texts) {
    pressed += t.find("E-STOP pressed by pid") != std::string::npos;
    summaries += t.find("more like it in the last second") != std::string::npos;
    rejections += t.find("rejected") != std::string::npos;
  }
  ASSERT_GT(presses, 0);
  EXPECT_EQ(pressed, presses);
  EXPECT_GT(summaries, 0);
  EXPECT_LT(rejections, 100) << "of " << sent << " rejected commands";
  const std::string log = rt.log();
  EXPECT_EQ(countOf(log, "E-STOP pressed by pid"), presses) << log.substr(0, 2000);
  EXPECT_LT(countOf(log, "\n"), 400) << "log lines for " << sent << " bad commands";
}

TEST(RtClients, AFifoAtTheSegmentPathHangsNobody) {
  const std::string name = uniqueName("fifo");
  const std::string path = "/dev/shm/nacelle-" + name;
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  RtProcess rt(name);
  EXPECT_FALSE(rt.ready());
  EXPECT_EQ(rt.exitCode(), 2) << "it must end, refusing, not block in open()";
  EXPECT_NE(rt.log().find("not a regular file"), std::string::npos) << rt.log();
  std::string err;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(ctl({"--name", name, "status"}, &err), 2) << err;
  EXPECT_EQ(ctl({"--name", name, "estop"}, &err), 2) << err;
  EXPECT_NE(err.find("not a shared-memory segment"), std::string::npos) << err;
  EXPECT_LT(std::chrono::steady_clock::now() - start, 3s);
  struct stat info {};
  EXPECT_EQ(::stat(path.c_str(), &info), 0) << "never deleted";
  ::unlink(path.c_str());
}

}  // namespace
}  // namespace nacelle::testing
