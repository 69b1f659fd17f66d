// SPDX-License-Identifier: GPL-3.0-or-later
// nacelle-rt as a user runs it: a real process, real shared memory, real clients.
#include <gtest/gtest.h>

#include <fstream>

#include <fcntl.h>
#include <sys/mman.h>

#include <nlohmann/json.hpp>

#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "integration/rt_process.hpp"
#include "link/command_names.hpp"
#include "support/commands.hpp"
#include "telemetry/archi_channels.hpp"
#include "telemetry/telemetry_channels.hpp"

namespace nacelle::testing {
namespace {

using link::CommandType;
using link::MachineState;
using namespace std::chrono_literals;

/// Sleeps while heartbeating, as a client that owns a motion must.
void sleepAlive(link::LinkClient& client, std::chrono::milliseconds time) {
  const auto end = std::chrono::steady_clock::now() + time;
  while (std::chrono::steady_clock::now() < end) {
    client.heartbeat();
    std::this_thread::sleep_for(10ms);
  }
}

int runCtl(const std::vector<std::string>& args, std::string* err = nullptr) {
  const std::string log =
      ::testing::TempDir() + "nacelle-ctl-" + std::to_string(::getpid()) + ".log";
  const pid_t pid = spawn(NACELLE_CTL_PATH, args, log);
  const int code = waitExit(pid, 20s);
  if (err) *err = readFile(log);
  return code;
}

TEST(RtProcess, MoveShowsInTelemetryWithoutGaps) {
  RtProcess rt(uniqueName("move"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkClient client(rt.name());
  ASSERT_EQ(client.request(command(CommandType::kEnable)).status, link::ReplyStatus::kAccepted);
  link::TelemetryReader reader = client.telemetry(true);
  const auto reply = client.request(link::presetCommand("archi-paper-return"), 2000ms);
  ASSERT_EQ(reply.status, link::ReplyStatus::kAccepted) << reply.text;

  // Read like the GUI does, at 60 Hz, for the whole preset (approach + 400 ms move).
  std::uint64_t count = 0, gaps = 0, previous = 0;
  double x_min = 1e9, x_max = -1e9;
  bool saw_moving = false;
  const int pose_x = link::channelIndex(client.channels(), "pose_x");
  ASSERT_GE(pose_x, 0);
  link::TelemetrySample s;
  const auto end = std::chrono::steady_clock::now() + 6s;
  while (std::chrono::steady_clock::now() < end) {
    while (reader.next(s)) {
      if (count > 0 && s.cycle != previous + 1) ++gaps;
      previous = s.cycle;
      ++count;
      x_min = std::min(x_min, s.channels[pose_x]);
      x_max = std::max(x_max, s.channels[pose_x]);
      saw_moving = saw_moving || s.state == static_cast<std::uint32_t>(MachineState::kMoving);
    }
    client.heartbeat();
    if (saw_moving && client.status().state == MachineState::kEnabled && count > 2000) break;
    std::this_thread::sleep_for(16ms);
  }
  EXPECT_TRUE(saw_moving);
  EXPECT_EQ(gaps, 0u);
  EXPECT_EQ(reader.missed(), 0u);
  EXPECT_GT(count, 4000u);
  EXPECT_GT(x_max - x_min, 0.35) << "the nacelle went from x = 0.95 to 1.35 and back";
  const link::Status st = client.status();
  EXPECT_EQ(st.last_motion_result, 1u);
  EXPECT_NEAR(st.pose[0], 0.95, 1e-3);
  EXPECT_EQ(rt.stop(), 0) << rt.log();
}

TEST(RtProcess, EstopStopsWithinOneCycle) {
  RtProcess rt(uniqueName("estop"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkClient client(rt.name());
  client.request(command(CommandType::kEnable));
  ASSERT_EQ(client.request(moveTo(1.3, -0.6, 0.2, 2.0), 2000ms).status,
            link::ReplyStatus::kAccepted);
  // 300 ms into the move on the RT's own clock, where the robot has speed to stop from: on a
  // loaded machine 300 ms of wall time can be a few cycles, and a stop from nearly nothing
  // ends in the cycle it begins.
  const double started = client.status().time;
  const auto give_up = std::chrono::steady_clock::now() + 5s;
  while (client.status().time < started + 0.3 && std::chrono::steady_clock::now() < give_up)
    sleepAlive(client, 10ms);
  ASSERT_EQ(client.status().state, MachineState::kMoving);
  link::TelemetryReader reader = client.telemetry(true);
  const link::Reply r = client.request(command(CommandType::kEstop));
  ASSERT_EQ(r.status, link::ReplyStatus::kAccepted);
  const std::uint64_t acted = r.cycle;  // the cycle that read the e-stop
  link::TelemetrySample s;
  std::uint64_t first_stopping = 0;
  const auto end = std::chrono::steady_clock::now() + 1s;
  while (first_stopping == 0 && std::chrono::steady_clock::now() < end) {
    while (reader.next(s))
      if (first_stopping == 0 && s.state != static_cast<std::uint32_t>(MachineState::kMoving))
        first_stopping = s.cycle;
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_GT(first_stopping, 0u) << "last state " << s.state << " motion " << s.motion
                                << " at cycle " << s.cycle << " (e-stop read in cycle " << acted
                                << ")\n"
                                << rt.log();
  // The cycle that reads the e-stop already publishes the stop: within one cycle, whatever the
  // load on this machine (cycles, not wall time, are counted).
  EXPECT_EQ(first_stopping, acted) << "stop began " << first_stopping - acted << " cycles later";
  EXPECT_EQ(s.state, static_cast<std::uint32_t>(MachineState::kEstop));
  EXPECT_EQ(s.motion, static_cast<std::uint32_t>(link::MotionKind::kStop))
      << "a stop from speed takes time";
  const auto end_stop = std::chrono::steady_clock::now() + 1s;
  while (client.status().motion != link::MotionKind::kNone &&
         std::chrono::steady_clock::now() < end_stop)
    std::this_thread::sleep_for(5ms);
  EXPECT_EQ(client.status().motion, link::MotionKind::kNone) << "drives off";
  EXPECT_EQ(client.status().state, MachineState::kEstop) << "latched";
}

TEST(RtProcess, KilledClientMidMoveEndsInAControlledStop) {
  RtProcess rt(uniqueName("kill"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkClient observer(rt.name());
  observer.request(command(CommandType::kEnable));
  const std::string log = ::testing::TempDir() + rt.name() + "-ctl.log";
  const pid_t ctl =
      spawn(NACELLE_CTL_PATH,
            {"--name", rt.name(), "move", "--pose", "1.3,-0.6,0.2", "--duration", "4"}, log);
  ASSERT_TRUE(waitState(observer, MachineState::kMoving, 3000ms, &observer)) << readFile(log);
  std::this_thread::sleep_for(300ms);
  ::kill(ctl, SIGKILL);
  waitExit(ctl, 2s);
  const auto killed = std::chrono::steady_clock::now();
  // Watchdog (0.25 s) plus a stop of a few tens of ms: holding well within a second.
  ASSERT_TRUE(waitState(observer, MachineState::kEnabled, 1500ms, &observer));
  EXPECT_LT(std::chrono::steady_clock::now() - killed, 1000ms);
  const link::Status s = observer.status();
  EXPECT_EQ(s.last_motion_result, 2u);  // stopped, not done
  EXPECT_LT(s.pose[0], 1.25);
  std::this_thread::sleep_for(100ms);  // the event log thread writes every 20 ms
  EXPECT_NE(rt.log().find("watchdog"), std::string::npos) << rt.log();
}

TEST(RtProcess, JogThatIsNotRefreshedStops) {
  RtProcess rt(uniqueName("jog"), {"--home", "1.1,-0.55,0.5"});
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkClient client(rt.name());
  client.request(command(CommandType::kEnable));
  link::Command jog = command(CommandType::kJog);
  jog.axis = 0;
  jog.velocity = 0.1;
  ASSERT_EQ(client.request(jog).status, link::ReplyStatus::kAccepted);
  EXPECT_EQ(client.status().state, MachineState::kMoving);
  // No refresh: the dead-man (0.2 s) brings it back to hold.
  EXPECT_TRUE(waitState(client, MachineState::kEnabled, 1000ms, &client));
  const double x = client.status().pose[0];
  std::this_thread::sleep_for(200ms);
  EXPECT_NEAR(client.status().pose[0], x, 2e-4);
}

TEST(RtProcess, BadCommandsAreRejectedAndTheProcessStaysUp) {
  RtProcess rt(uniqueName("bad"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkClient client(rt.name());
  client.request(command(CommandType::kEnable));
  const link::Reply nan = client.request(moveTo(1.1, std::nan(""), 0.0, 1.0));
  EXPECT_EQ(nan.reason, link::RejectReason::kNotFinite);
  const link::Reply far = client.request(moveTo(1.1, -0.95, 0.0, 1.0), 2000ms);
  EXPECT_EQ(far.reason, link::RejectReason::kUnreachable) << far.text;
  const link::Reply fast = client.request(moveTo(1.35, -0.65, 0.0, 0.25), 2000ms);
  EXPECT_EQ(fast.reason, link::RejectReason::kLimit) << fast.text;
  EXPECT_NE(std::string(fast.text).find("m/s"), std::string::npos) << fast.text;
  link::Command fast_jog = command(CommandType::kJog);
  fast_jog.velocity = 50.0;
  EXPECT_EQ(client.request(fast_jog).reason, link::RejectReason::kOutOfRange);
  std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(client.rtAlive());
  EXPECT_EQ(client.status().state, MachineState::kEnabled);
  // nacelle-ctl prints the reason and exits 1.
  std::string err;
  EXPECT_EQ(runCtl({"--name", rt.name(), "move", "--pose", "1.1,-0.95,0", "--duration", "1"}, &err),
            1);
  EXPECT_NE(err.find("rejected (unreachable)"), std::string::npos) << err;
}

TEST(RtProcess, ClientOfAnotherAbiIsRefused) {
  RtProcess rt(uniqueName("abi"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  try {
    link::LinkClient client(rt.name(), link::kAbiVersion + 1);
    FAIL() << "attached across ABIs";
  } catch (const link::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("speaks link ABI"), std::string::npos) << e.what();
  }
}

TEST(RtProcess, TwoInstancesCoexistAndANameIsNeverStolen) {
  RtProcess a(uniqueName("a")), b(uniqueName("b"));
  ASSERT_TRUE(a.ready()) << a.log();
  ASSERT_TRUE(b.ready()) << b.log();
  link::LinkClient ca(a.name()), cb(b.name());
  ca.request(command(CommandType::kEnable));
  EXPECT_EQ(ca.status().state, MachineState::kEnabled);
  EXPECT_EQ(cb.status().state, MachineState::kDisabled) << "commands reach their own instance";
  RtProcess thief(a.name());
  EXPECT_FALSE(thief.ready());
  EXPECT_EQ(thief.exitCode(), 2);
  EXPECT_NE(thief.log().find("another nacelle-rt"), std::string::npos) << thief.log();
  EXPECT_TRUE(ca.rtAlive());
}

TEST(RtProcess, StaleSegmentOfADeadProcessIsReplaced) {
  const std::string name = uniqueName("stale");
  {
    RtProcess first(name);
    ASSERT_TRUE(first.ready()) << first.log();
    first.kill9();  // leaves /nacelle-NAME behind
    first.keepSegment();
  }
  EXPECT_THROW(link::LinkClient{name}, link::LinkError);
  RtProcess second(name);
  ASSERT_TRUE(second.ready()) << second.log();
  EXPECT_NE(second.log().find("replaced a stale"), std::string::npos) << second.log();
}

TEST(RtProcess, SigtermStopsCleanlyRemovesTheSegmentAndWritesStatistics) {
  const std::string stats = ::testing::TempDir() + uniqueName("stats") + ".json";
  RtProcess rt(uniqueName("term"), {"--stats-json", stats});
  ASSERT_TRUE(rt.ready()) << rt.log();
  {
    link::LinkClient client(rt.name());
    client.request(command(CommandType::kEnable));
    std::this_thread::sleep_for(300ms);
  }
  EXPECT_EQ(rt.stop(), 0) << rt.log();
  EXPECT_LT(::shm_open(("/nacelle-" + rt.name()).c_str(), O_RDONLY, 0), 0) << "segment removed";
  const auto j = nlohmann::json::parse(readFile(stats));
  EXPECT_GT(j["cycles"].get<double>(), 500);
  EXPECT_TRUE(j["wake_latency_us"]["p99"].is_number());
  // The slowest cycles, slowest first, the first of them the maximum, each with its number.
  const auto& slowest = j["slowest_cycles"];
  ASSERT_EQ(slowest.size(), 8u) << j.dump();
  EXPECT_EQ(slowest[0]["compute_us"].get<double>(), j["compute_us"]["max"].get<double>());
  for (std::size_t k = 1; k < slowest.size(); ++k) {
    EXPECT_LE(slowest[k]["compute_us"].get<double>(), slowest[k - 1]["compute_us"].get<double>());
    EXPECT_LT(slowest[k]["cycle"].get<double>(), j["cycles"].get<double>());
    EXPECT_NEAR(slowest[k]["at_s"].get<double>(), slowest[k]["cycle"].get<double>() / 2000.0,
                1e-9);
  }
  EXPECT_NE(rt.log().find("state stopping -> disabled"), std::string::npos) << rt.log();
}

TEST(RtProcess, CtlWatchReportsGapFreeTelemetryAtTheLoopRate) {
  RtProcess rt(uniqueName("watch"));
  ASSERT_TRUE(rt.ready()) << rt.log();
  const std::string out = ::testing::TempDir() + rt.name() + "-watch.json";
  const std::string command_line = std::string(NACELLE_CTL_PATH) + " --name " + rt.name() +
                                   " --json watch --duration 1.5 > " + out;
  ASSERT_EQ(std::system(command_line.c_str()), 0);
  const auto j = nlohmann::json::parse(readFile(out));
  EXPECT_EQ(j["gaps"], 0);
  EXPECT_GT(j["samples"].get<int>(), 2500);
  EXPECT_NEAR(j["rate_hz"].get<double>(), 2000.0, 20.0);
  // The robot's quantities are its channels, by name.
  EXPECT_TRUE(j["last"]["channels"]["q4"].is_number());
  EXPECT_TRUE(j["last"]["channels"]["F_min-inf_4"].is_number());
  EXPECT_FALSE(j["last"].contains("q")) << "no robot's field outside its channels";
}

/// The shipped config of `robot` with `from` replaced by `to`, in a file of its own.
std::string shippedConfigWith(const std::string& robot, const std::string& from,
                              const std::string& to) {
  std::string text = readFile(config::defaultRobotConfig(robot).string());
  const std::size_t at = text.find(from);
  if (at == std::string::npos)
    ADD_FAILURE() << "the shipped config has no '" << from << "'";
  else
    text.replace(at, from.size(), to);
  const std::string file = ::testing::TempDir() + uniqueName(robot) + ".yaml";
  std::ofstream(file) << text;
  return file;
}

TEST(RtProcess, TheStatusCarriesTheLimitOfTheConfigItRuns) {
  RtProcess archi(
      uniqueName("limit"),
      {"--config", shippedConfigWith("archi", "max_force: {value: 750", "max_force: {value: 600")});
  ASSERT_TRUE(archi.ready()) << archi.log();
  EXPECT_EQ(link::LinkClient(archi.name()).status().drive_limit, 600.0);
  RtProcess dextar(uniqueName("limit"), {"--robot", "dextar"});
  ASSERT_TRUE(dextar.ready()) << dextar.log();
  EXPECT_EQ(link::LinkClient(dextar.name()).status().drive_limit,
            config::loadDextarConfig(config::defaultRobotConfig("dextar")).control.torque_limit);
}

TEST(RtProcess, CtlCompareTableMatchesTheTelemetryAndReturnsToTheStart) {
  // Drives weaker than the shipped ones: the table's margins are to nacelle-rt's limit, not to
  // the one in the config nacelle-ctl has at hand.
  RtProcess rt(
      uniqueName("compare"),
      {"--config", shippedConfigWith("archi", "max_force: {value: 750", "max_force: {value: 600")});
  ASSERT_TRUE(rt.ready()) << rt.log();
  link::LinkClient observer(rt.name());
  observer.request(command(CommandType::kEnable));
  link::TelemetryReader reader = observer.telemetry(true);
  const std::string out = ::testing::TempDir() + rt.name() + "-compare.json";
  const std::string log = ::testing::TempDir() + rt.name() + "-compare.log";
  // nacelle-ctl's stdout goes to /dev/null from spawn(); use the shell to keep the JSON.
  const std::string command_line = std::string(NACELLE_CTL_PATH) + " --name " + rt.name() +
                                   " --json compare --pose 1.1,-0.55,1.2 --duration 0.4 > " + out +
                                   " 2> " + log;
  std::thread ctl([&] { EXPECT_EQ(std::system(command_line.c_str()), 0) << readFile(log); });
  // Read every sample while the comparison runs, as a recorder would.
  struct Figures {
    double peak = 0.0, sum_squares = 0.0;
    std::uint64_t samples = 0;
  } figures[3];
  const telemetry::ChannelReader<telemetry::ArchiRecord> record(observer.channels());
  link::TelemetrySample sample;
  const auto end = std::chrono::steady_clock::now() + 30s;
  bool done = false;
  while (!done && std::chrono::steady_clock::now() < end) {
    while (reader.next(sample)) {
      const telemetry::ArchiRecord s = record.read(sample);
      if (s.comparison_run == 0) continue;
      Figures& f = figures[s.comparison_run - 1];
      for (const double force : s.applied) f.peak = std::max(f.peak, std::abs(force));
      for (const double force : s.applied) f.sum_squares += force * force;
      ++f.samples;
    }
    observer.heartbeat();
    const link::Status st = observer.status();
    done = st.experiment.state == link::ExperimentState::kDone ||
           st.experiment.state == link::ExperimentState::kFailed;
    std::this_thread::sleep_for(16ms);
  }
  ctl.join();
  while (reader.next(sample)) {
  }
  EXPECT_EQ(reader.missed(), 0u);
  const auto j = nlohmann::json::parse(readFile(out));
  EXPECT_EQ(j["returned_to_start"], true);
  EXPECT_EQ(j["force_limit"].get<double>(), 600.0);
  const char* names[3] = {"two-arm", "min-2", "min-inf"};
  for (int k = 0; k < 3; ++k) {
    const auto& row = j["strategies"][names[k]];
    EXPECT_EQ(row["samples"].get<std::uint64_t>(), figures[k].samples) << names[k];
    EXPECT_DOUBLE_EQ(row["peak_force"].get<double>(), figures[k].peak) << names[k];
    EXPECT_NEAR(row["rms_force"].get<double>(),
                std::sqrt(figures[k].sum_squares / (4.0 * static_cast<double>(figures[k].samples))),
                1e-9 * row["rms_force"].get<double>())
        << names[k];
  }
  EXPECT_LT(j["strategies"]["min-inf"]["peak_force"].get<double>(),
            j["strategies"]["min-2"]["peak_force"].get<double>());
}

TEST(RtProcess, BadStartOptionsAreOneLineErrors) {
  struct Case {
    std::vector<std::string> args;
    const char* words;
  };
  const Case cases[] = {
      {{"--robot", "scara"}, "unknown robot 'scara'"},
      {{"--robot", "dextar", "--home", "0,0.05"}, "assembly mode +1"},
      {{"--name", "bad/name"}, "instance name may hold"},
      {{"--rate", "5"}, "--rate"},
      {{"--home", "1.0,-0.95,0"}, "unreachable"},
      {{"--config", "/nonexistent.yaml"}, "no such file"},
      {{"--priority", "200"}, "--priority"},
      {{"--config", "/tmp"}, "not a regular file"},
      {{"--config", ""}, "--config: expected a file"},
      {{"--home", ""}, "--home: expected X,Y,THETA"},
      {{"--cpu", "-5"}, "--cpu: expected a CPU"},
      {{"--drives", "mesa"}, "--drives: expected sim or hal, got 'mesa'"},
      {{"--drives", "hal"}, "start it with nacelle-hal FILE.hal"},
  };
  for (const Case& c : cases) {
    const std::string log = ::testing::TempDir() + "nacelle-rt-bad.log";
    const pid_t pid = spawn(NACELLE_RT_PATH, c.args, log);
    EXPECT_EQ(waitExit(pid, 5s), 2) << c.words;
    const std::string err = readFile(log);
    EXPECT_NE(err.find(c.words), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
}

TEST(RtProcess, ARobotConfiguredForHalIsRefusedUnlessSimulatedOnPurpose) {
  // The lab's config says its drives are in HAL: nacelle-rt does not pretend to drive them.
  std::string text = readFile(NACELLE_SOURCE_DIR "/resources/robots/archi.yaml");
  const std::string sim = "  backend: sim";
  text.replace(text.find(sim), sim.size(), "  backend: hal");
  const std::string config = ::testing::TempDir() + "nacelle-rt-hal.yaml";
  std::ofstream(config) << text;
  const std::string log = ::testing::TempDir() + "nacelle-rt-hal.log";
  EXPECT_EQ(waitExit(spawn(NACELLE_RT_PATH, {"--config", config}, log), 5s), 2);
  EXPECT_NE(readFile(log).find("hardware.backend is hal"), std::string::npos) << readFile(log);
  // --drives sim simulates that robot all the same.
  RtProcess rt(uniqueName("halcfg"), {"--config", config, "--drives", "sim"});
  EXPECT_TRUE(rt.ready()) << rt.log();
}

}  // namespace
}  // namespace nacelle::testing
