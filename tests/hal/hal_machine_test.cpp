// SPDX-License-Identifier: GPL-3.0-or-later
// Nacelle's machine in LinuxCNC's HAL, as a lab runs it: nacelle-hal with the shipped
// archi-sim.hal / dextar-sim.hal and a real rtapi_app, nacelle-ctl and halcmd from outside.
// The paper's move gives the same peaks as nacelle-rt standalone; the e-stop chain, an
// amplifier fault, an amplifier that never gets ready and a stopped HAL thread are seen as an
// operator would see them; unloading leaves nothing. HAL is one per machine: these tests hold
// the ctest resource lock `linuxcnc-hal`.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "integration/ctl_run.hpp"
#include "link/link_client.hpp"
#include "robots/five_bar/five_bar_kinematics.hpp"
#include "support/plant_truth_config.hpp"
#include "telemetry/archi_channels.hpp"
#include "telemetry/telemetry_channels.hpp"
#include "trajectory/archi_paper_move.hpp"

namespace nacelle {
namespace {

using namespace std::chrono_literals;
using testing::ctl;

/// The environment halcmd needs to reach the HAL that nacelle-hal started as `name`.
std::string halEnvironment(const std::string& name) {
  std::string env = "RTAPI_FIFO_PATH=/tmp/nacelle-hal-" + name + ".rtapi_fifo";
  if (::geteuid() == 0) env += " RTAPI_UID=" + std::to_string(65534);
  return env;
}

class HalMachine {
 public:
  /// `options` go to nacelle-hal before the file (--config FILE).
  HalMachine(const std::string& hal_file, const std::string& name,
             std::vector<std::string> options = {})
      : name_(name), log_(::testing::TempDir() + name + "-hal.log") {
    std::vector<std::string> args = {"--name", name};
    args.insert(args.end(), options.begin(), options.end());
    // A shipped file by name, or a test's own by its path.
    args.push_back(hal_file.front() == '/'
                       ? hal_file
                       : std::string(NACELLE_SOURCE_DIR) + "/resources/hal/" + hal_file);
    pid_ = testing::spawn(NACELLE_HAL_PATH, args, log_);
  }
  ~HalMachine() { stop(); }

  /// Until the machine cycles and nacelle-hal has said what it got (false after 20 s).
  bool ready() {
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < end) {
      if (log().find("halcmd from another shell") != std::string::npos) return true;
      if (testing::waitExit(pid_, 10ms) >= 0) {
        exited_ = true;
        return false;
      }
    }
    return false;
  }

  /// SIGTERM, and nacelle-hal's exit status.
  int stop() {
    if (exited_) return exit_;
    ::kill(pid_, SIGTERM);
    exit_ = testing::waitExit(pid_, 20s);
    exited_ = true;
    return exit_;
  }

  /// SIGKILL, as a crash or the OOM killer would end it: no unload, no controlled stop of its
  /// own. Left unreaped (a zombie, as under a parent that has not looked yet) until reap().
  void kill9() { ::kill(pid_, SIGKILL); }
  int reap() {
    exit_ = testing::waitExit(pid_, 5s);
    exited_ = true;
    return exit_;
  }

  /// halcmd `args` against this HAL; its exit status.
  int halcmd(const std::string& args) const {
    const std::string line = halEnvironment(name_) + " halcmd " + args + " >> " + log_ + " 2>&1";
    const int status = std::system(line.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  }
  std::string getp(const std::string& pin) const {
    const std::string out = ::testing::TempDir() + name_ + "-getp.txt";
    std::system(
        (halEnvironment(name_) + " halcmd getp " + pin + " > " + out + " 2>/dev/null").c_str());
    std::string v = testing::readFile(out);
    while (!v.empty() && (v.back() == '\n' || v.back() == ' ')) v.pop_back();
    return v;
  }

  link::Status status() const { return link::LinkMonitor(name_).status(); }
  bool waitState(link::MachineState state, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (status().state == state) return true;
      std::this_thread::sleep_for(2ms);
    }
    return status().state == state;
  }

  std::string log() const { return testing::readFile(log_); }
  const std::string& name() const { return name_; }

 private:
  std::string name_, log_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int exit_ = -1;
};

bool halUsable(std::string& why) {
  if (::access("/usr/bin/rtapi_app", X_OK) != 0) {
    why = "LinuxCNC's rtapi_app is not installed (linuxcnc-uspace)";
    return false;
  }
  if (::geteuid() != 0 && ::access("/usr/lib/linuxcnc/modules/nacelle.so", R_OK) != 0) {
    why = "the nacelle component is not in LinuxCNC's module folder and linking it needs root";
    return false;
  }
  return true;
}

#define REQUIRE_HAL()                         \
  do {                                        \
    std::string why;                          \
    if (!halUsable(why)) GTEST_SKIP() << why; \
  } while (false)

std::string uniqueName(const char* what) {
  return std::string("hal-") + what + "-" + std::to_string(::getpid());
}

double peak(const std::string& table, const std::string& strategy) {
  const std::size_t at = table.find("\n" + strategy);
  if (at == std::string::npos) return -1.0;
  return std::strtod(table.c_str() + at + 1 + strategy.size(), nullptr);
}

TEST(HalMachine, ThePapersMoveGivesTheSamePeaksAsNacelleRtStandalone) {
  REQUIRE_HAL();
  std::string standalone;
  {
    testing::RtProcess rt(testing::uniqueName("hal-reference"));
    ASSERT_TRUE(rt.ready()) << rt.log();
    ASSERT_EQ(ctl({"--name", rt.name(), "enable"}), 0);
    ASSERT_EQ(
        ctl({"--name", rt.name(), "compare", "--preset", "archi-paper"}, nullptr, &standalone), 0);
  }
  HalMachine hal("archi-sim.hal", uniqueName("paper"));
  ASSERT_TRUE(hal.ready()) << hal.log();
  std::string err;
  ASSERT_EQ(ctl({"--name", hal.name(), "enable"}, &err), 0) << err;
  std::string through_hal;
  ASSERT_EQ(ctl({"--name", hal.name(), "compare", "--preset", "archi-paper"}, &err, &through_hal),
            0)
      << err;
  for (const char* strategy : {"two-arm", "min-2", "min-inf"}) {
    const double reference = peak(standalone, strategy), measured = peak(through_hal, strategy);
    ASSERT_GT(reference, 50.0) << standalone;
    EXPECT_NEAR(measured, reference, 0.02 * reference) << strategy << "\n" << through_hal;
  }
  EXPECT_EQ(hal.stop(), 0) << hal.log();
}

TEST(HalMachine, OpeningTheEstopChainDuringAMoveLatchesTheEstopAndDropsEveryEnable) {
  REQUIRE_HAL();
  HalMachine hal("archi-sim.hal", uniqueName("estop"));
  ASSERT_TRUE(hal.ready()) << hal.log();
  ASSERT_EQ(ctl({"--name", hal.name(), "enable"}), 0);
  ASSERT_EQ(hal.getp("nacelle.drive.1.amp-enable"), "TRUE");
  std::thread mover([&] {
    ctl({"--name", hal.name(), "move", "--pose", "1.3,-0.6,0", "--duration", "3"});
  });
  const bool moving = hal.waitState(link::MachineState::kMoving, 2s);
  if (!moving) mover.join();
  ASSERT_TRUE(moving);
  ASSERT_EQ(hal.halcmd("sets estop-ok FALSE"), 0);
  EXPECT_TRUE(hal.waitState(link::MachineState::kEstop, 100ms)) << "latched at once";
  mover.join();                        // its move ended, stopped
  std::this_thread::sleep_for(500ms);  // the e-stop's controlled stop, then drives off
  for (int n = 1; n <= 4; ++n)
    EXPECT_EQ(hal.getp("nacelle.drive." + std::to_string(n) + ".amp-enable"), "FALSE") << n;
  std::string out;
  ctl({"--name", hal.name(), "status"}, nullptr, &out);
  EXPECT_NE(out.find("e-stop"), std::string::npos) << out;
  EXPECT_NE(out.find("estop-ok"), std::string::npos) << out;
  // Its source named: "pressed by pid 0" before.
  EXPECT_NE(out.find("latched by the e-stop chain (estop-ok)"), std::string::npos) << out;
  EXPECT_EQ(out.find("pid 0"), std::string::npos) << out;
  EXPECT_EQ(hal.status().estop_source, link::EstopSource::kEstopChain);
  std::string err;
  EXPECT_NE(ctl({"--name", hal.name(), "reset"}, &err), 0) << "the chain is still open";
  EXPECT_NE(err.find("e-stop chain is open"), std::string::npos) << err;
  ASSERT_EQ(hal.halcmd("sets estop-ok TRUE"), 0);
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(ctl({"--name", hal.name(), "reset"}, &err), 0) << err;
  EXPECT_TRUE(hal.waitState(link::MachineState::kDisabled, 1s));
}

TEST(HalMachine, AnInjectedAmplifierFaultOnDrive2FaultsTheMachineNamingIt) {
  REQUIRE_HAL();
  HalMachine hal("archi-sim.hal", uniqueName("fault"));
  ASSERT_TRUE(hal.ready()) << hal.log();
  ASSERT_EQ(ctl({"--name", hal.name(), "enable"}), 0);
  ASSERT_EQ(hal.halcmd("setp nacelle_sim_robot.drive.2.inject-fault TRUE"), 0);
  ASSERT_TRUE(hal.waitState(link::MachineState::kFault, 200ms));
  const link::Status s = hal.status();
  EXPECT_EQ(std::string(s.fault), "drive 2: amplifier fault");
  EXPECT_EQ(s.fault_drives, 1u << 1);
  EXPECT_EQ(hal.getp("nacelle.fault"), "TRUE");
  EXPECT_EQ(hal.getp("nacelle.drive.3.amp-enable"), "FALSE") << "every enable dropped";
}

// A lab calibrates its board with setp (the parameters of each drive); a calibration set while
// the drives are on waits for them to be off, so nothing jumps under a moving robot.
TEST(HalMachine, CalibrationParametersTakeEffectOnlyWithTheDrivesOff) {
  REQUIRE_HAL();
  HalMachine hal("archi-sim.hal", uniqueName("calibration"));
  ASSERT_TRUE(hal.ready()) << hal.log();
  EXPECT_EQ(hal.getp("nacelle.drive.1.position-scale"), "1");
  EXPECT_EQ(hal.getp("nacelle.drive.1.command-scale"), "1");
  ASSERT_EQ(ctl({"--name", hal.name(), "enable"}), 0);
  ASSERT_TRUE(hal.waitState(link::MachineState::kEnabled, 500ms));
  const double x0 = hal.status().pose[0];
  ASSERT_EQ(hal.halcmd("setp nacelle.drive.1.position-offset 0.002"), 0);
  ASSERT_EQ(hal.halcmd("setp nacelle.drive.2.position-offset 0.002"), 0);
  ASSERT_EQ(hal.halcmd("setp nacelle.drive.3.position-offset 0.002"), 0);
  ASSERT_EQ(hal.halcmd("setp nacelle.drive.4.position-offset 0.002"), 0);
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(hal.status().state, link::MachineState::kEnabled) << hal.status().fault;
  EXPECT_NEAR(hal.status().pose[0], x0, 2e-4) << "not while enabled";
  ASSERT_EQ(ctl({"--name", hal.name(), "disable"}), 0);
  std::this_thread::sleep_for(200ms);
  // Every carriage 2 mm further: the nacelle estimate moves 2 mm in x.
  EXPECT_NEAR(hal.status().pose[0], x0 + 0.002, 3e-4);
  EXPECT_NE(hal.status().state, link::MachineState::kFault) << hal.status().fault;
}

// The lab's calibration lives in its robot configuration: the parameters start there.
TEST(HalMachine, TheConfigurationsCalibrationIsWhereTheParametersStart) {
  REQUIRE_HAL();
  std::string text = testing::readFile(NACELLE_SOURCE_DIR "/resources/robots/archi.yaml");
  const std::string from = "position_offset: {value: [0, 0, 0, 0]";
  text.replace(text.find(from), from.size(),
               "position_offset: {value: [0.002, 0.002, 0.002, 0.002]");
  const std::string config = ::testing::TempDir() + uniqueName("calibrated") + ".yaml";
  std::ofstream(config) << text;
  HalMachine hal("archi-sim.hal", uniqueName("calibrated"), {"--config", config});
  ASSERT_TRUE(hal.ready()) << hal.log();
  EXPECT_EQ(hal.getp("nacelle.drive.3.position-offset"), "0.002");
  EXPECT_EQ(hal.getp("nacelle.drive.3.position-scale"), "1");
  // Every carriage read 2 mm further from its first cycle on: the estimate is 2 mm along x
  // from where the simulated robot stands (the paper's start).
  std::this_thread::sleep_for(100ms);
  EXPECT_NEAR(hal.status().pose[0], trajectory::kArchiPaperStart.x() + 0.002, 3e-4);
}

// Amplifiers latch their faults. Reset pulses their fault-reset inputs and waits for the
// faults to clear; while the cause remains it is refused after 500 ms, naming the drive.
TEST(HalMachine, ResetPulsesTheAmplifiersFaultResetAndWaitsForTheFaultToClear) {
  REQUIRE_HAL();
  HalMachine hal("archi-sim.hal", uniqueName("ampreset"));
  ASSERT_TRUE(hal.ready()) << hal.log();
  ASSERT_EQ(ctl({"--name", hal.name(), "enable"}), 0);
  ASSERT_EQ(hal.halcmd("setp nacelle_sim_robot.drive.2.inject-fault TRUE"), 0);
  ASSERT_TRUE(hal.waitState(link::MachineState::kFault, 200ms));
  std::string err, out;
  // The cause is still there: refused after the pulse and the wait.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(ctl({"--name", hal.name(), "reset"}, &err, &out), 1);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 450ms);
  EXPECT_NE((out + err).find("drive 2 still reports an amplifier fault"), std::string::npos)
      << out << err;
  EXPECT_EQ(hal.status().state, link::MachineState::kFault);
  // The cause gone, the fault stays latched at the amplifier until the pulse clears it.
  ASSERT_EQ(hal.halcmd("setp nacelle_sim_robot.drive.2.inject-fault FALSE"), 0);
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(hal.getp("nacelle.drive.2.amp-fault"), "TRUE") << "latched";
  EXPECT_EQ(ctl({"--name", hal.name(), "reset"}, &err, &out), 0) << out << err;
  EXPECT_EQ(hal.status().state, link::MachineState::kDisabled);
  EXPECT_EQ(hal.getp("nacelle.drive.2.amp-fault"), "FALSE");
  EXPECT_EQ(hal.getp("nacelle.drive.2.amp-fault-reset"), "FALSE") << "a pulse, not a level";
  EXPECT_EQ(ctl({"--name", hal.name(), "enable"}), 0);
}

TEST(HalMachine, AnAmplifierThatNeverGetsReadyFailsTheEnableNamingIt) {
  REQUIRE_HAL();
  HalMachine hal("archi-sim.hal", uniqueName("ready"));
  ASSERT_TRUE(hal.ready()) << hal.log();
  ASSERT_EQ(hal.halcmd("setp nacelle_sim_robot.drive.3.inject-not-ready TRUE"), 0);
  // `enable` waits for every ready and says it failed (it exited 0 before, the fault came
  // 200 ms later).
  std::string err;
  EXPECT_EQ(ctl({"--name", hal.name(), "enable"}, &err), 1);
  EXPECT_NE(err.find("enable failed: drive 3 did not become ready"), std::string::npos) << err;
  ASSERT_TRUE(hal.waitState(link::MachineState::kFault, 1s));
  EXPECT_EQ(std::string(hal.status().fault), "drive 3 did not become ready within 200 ms");
}

TEST(HalMachine, AStoppedHalThreadIsReportedAsAnRtThatDoesNotRespond) {
  REQUIRE_HAL();
  HalMachine hal("archi-sim.hal", uniqueName("stopped"));
  ASSERT_TRUE(hal.ready()) << hal.log();
  const std::string w0 = hal.getp("nacelle.watchdog");
  ASSERT_EQ(hal.halcmd("stop"), 0);
  const auto stopped = std::chrono::steady_clock::now();
  std::string err;
  while (ctl({"--name", hal.name(), "status"}, &err) == 0 &&
         std::chrono::steady_clock::now() - stopped < 3s)
    std::this_thread::sleep_for(50ms);
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - stopped).count();
  EXPECT_NE(err.find("not responding"), std::string::npos) << err;
  EXPECT_LT(took, 1.5) << "within about a second";
  const std::string w1 = hal.getp("nacelle.watchdog");
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(hal.getp("nacelle.watchdog"), w1) << "the watchdog pin stops toggling";
  ASSERT_EQ(hal.halcmd("start"), 0);
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(ctl({"--name", hal.name(), "status"}, &err), 0) << err;
}

/// Live rtapi_app processes (zombies are not).
int rtapiAppsRunning() {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string pid = e.path().filename();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (testing::readFile(e.path() / "comm") != "rtapi_app\n") continue;
    const std::string stat = testing::readFile(e.path() / "stat");
    const std::size_t close = stat.rfind(')');
    n += close != std::string::npos && stat.size() > close + 2 && stat[close + 2] != 'Z';
  }
  return n;
}

TEST(HalMachine, ASigkilledNacelleHalStopsTheRobotAndTheNextOneCleansUp) {
  REQUIRE_HAL();
  const std::string name = uniqueName("sigkill");
  auto hal = std::make_unique<HalMachine>("archi-sim.hal", name);
  ASSERT_TRUE(hal->ready()) << hal->log();
  std::string err;
  ASSERT_EQ(ctl({"--name", name, "enable"}, &err), 0) << err;
  const pid_t mover = testing::spawn(NACELLE_CTL_PATH, {"--name", name, "preset", "archi-paper"},
                                     ::testing::TempDir() + name + "-move.log");
  const link::LinkMonitor monitor(name);
  const auto moving_by = std::chrono::steady_clock::now() + 2s;
  while (monitor.status().state != link::MachineState::kMoving &&
         std::chrono::steady_clock::now() < moving_by)
    std::this_thread::sleep_for(1ms);
  std::this_thread::sleep_for(100ms);  // mid-move, near its top speed
  ASSERT_EQ(monitor.status().state, link::MachineState::kMoving);
  hal->kill9();
  const auto killed = std::chrono::steady_clock::now();
  // The machine, left alone in rtapi_app, makes its controlled stop and switches the drives off.
  link::Status s = monitor.status();
  while (s.state != link::MachineState::kDisabled &&
         std::chrono::steady_clock::now() - killed < 2s) {
    std::this_thread::sleep_for(1ms);
    s = monitor.status();
  }
  const double took_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - killed).count();
  EXPECT_EQ(s.state, link::MachineState::kDisabled) << hal->log();
  EXPECT_LT(took_ms, 100.0) << "drives off within 100 ms of nacelle-hal's death";
  std::printf("drives off %.1f ms after nacelle-hal's SIGKILL\n", took_ms);
  EXPECT_EQ(hal->getp("nacelle.enabled"), "FALSE");
  EXPECT_EQ(hal->getp("nacelle.drive.1.amp-enable"), "FALSE");
  const std::string hal_log = testing::readFile("/tmp/nacelle-hal-" + name + ".log");
  EXPECT_NE(hal_log.find("its host nacelle-hal (pid"), std::string::npos) << hal_log;
  // Nothing enables it again: nobody would be there to stop it.
  EXPECT_EQ(ctl({"--name", name, "enable"}, &err), 1);
  EXPECT_NE(err.find("nacelle-hal) is gone"), std::string::npos) << err;
  hal->reap();
  testing::waitExit(mover, 5s);
  // The next nacelle-hal under the name cleans up what the dead one left, and starts.
  hal = std::make_unique<HalMachine>("archi-sim.hal", name);
  ASSERT_TRUE(hal->ready()) << hal->log();
  EXPECT_NE(hal->log().find("cleaning up the HAL a dead nacelle-hal left"), std::string::npos)
      << hal->log();
  EXPECT_NE(testing::readFile("/tmp/nacelle-hal-" + name + ".log.previous").find("its host"),
            std::string::npos)
      << "the dead one's log is kept";
  EXPECT_EQ(rtapiAppsRunning(), 1);
  EXPECT_EQ(ctl({"--name", name, "enable"}, &err), 0) << err;
  // And it exits only once rtapi_app is gone: the next one can start at once.
  EXPECT_EQ(hal->stop(), 0) << hal->log();
  EXPECT_EQ(rtapiAppsRunning(), 0) << hal->log();
}

std::string halLog(const std::string& name) {
  return testing::readFile("/tmp/nacelle-hal-" + name + ".log");
}

TEST(HalMachine, ACommandScaleOfZeroIsRefusedAndGetpReadsWhatIsInForce) {
  REQUIRE_HAL();
  HalMachine hal("archi-sim.hal", uniqueName("cmdscale"));
  ASSERT_TRUE(hal.ready()) << hal.log();
  // Accepted before: drive 3 then sent 0 N while the machine believed it pushed.
  ASSERT_EQ(hal.halcmd("setp nacelle.drive.3.command-scale 0"), 0);
  std::this_thread::sleep_for(100ms);
  EXPECT_DOUBLE_EQ(std::stod(hal.getp("nacelle.drive.3.command-scale")), 1.0)
      << "set back to the scale in force";
  EXPECT_NE(halLog(hal.name()).find("drive.3: a position-scale or command-scale of 0"),
            std::string::npos)
      << halLog(hal.name());
  ASSERT_EQ(hal.halcmd("setp nacelle.drive.3.command-scale 2"), 0);
  std::this_thread::sleep_for(50ms);
  EXPECT_DOUBLE_EQ(std::stod(hal.getp("nacelle.drive.3.command-scale")), 2.0) << "a good one stays";
}

TEST(HalMachine, AnOffsetThatDisagreesWithTheOtherDrivesIsRefusedAtEnableNamingIt) {
  REQUIRE_HAL();
  HalMachine hal("archi-sim.hal", uniqueName("offset"));
  ASSERT_TRUE(hal.ready()) << hal.log();
  ASSERT_EQ(hal.halcmd("setp nacelle.drive.1.position-offset 0.5"), 0);
  std::this_thread::sleep_for(100ms);
  std::string err;
  // It enabled before, and held with the four drives 0.29 m from agreeing.
  EXPECT_EQ(ctl({"--name", hal.name(), "enable"}, &err), 1);
  EXPECT_NE(err.find("the calibration of drive 1 changed since start"), std::string::npos) << err;
  EXPECT_EQ(hal.status().state, link::MachineState::kDisabled);
  ASSERT_EQ(hal.halcmd("setp nacelle.drive.1.position-offset 0"), 0);
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(ctl({"--name", hal.name(), "enable"}, &err), 0) << err;
}

TEST(HalMachine, AStallWhileEnabledFaultsWithItsLengthAndLeavesTheLatencyFiguresAlone) {
  REQUIRE_HAL();
  HalMachine hal("archi-sim.hal", uniqueName("stall"));
  ASSERT_TRUE(hal.ready()) << hal.log();
  std::string err;
  ASSERT_EQ(ctl({"--name", hal.name(), "enable"}, &err), 0) << err;
  ASSERT_EQ(hal.halcmd("stop"), 0);
  std::this_thread::sleep_for(600ms);
  ASSERT_EQ(hal.halcmd("start"), 0);
  ASSERT_TRUE(hal.waitState(link::MachineState::kFault, 1s)) << "no fault after a 0.6 s stall";
  const std::string fault = hal.status().fault;
  EXPECT_NE(fault.find("the control thread stalled for"), std::string::npos) << fault;
  const double stalled_ms = std::strtod(fault.c_str() + fault.find("for ") + 4, nullptr);
  EXPECT_GT(stalled_ms, 500.0) << fault;
  EXPECT_LT(stalled_ms, 5000.0) << fault;
  // The figures after it are the thread's, not the stall's (p50 = p99 = 9.4 s for good before).
  std::this_thread::sleep_for(500ms);
  const link::Status s = hal.status();
  EXPECT_LT(s.wake_latency.p50, 10'000.0) << "µs";
  EXPECT_GT(s.wake_latency.max, 500'000.0) << "the stall is the worst one, counted once";
}

TEST(HalMachine, ALimitSwitchOpenedDuringAMoveFaultsNamingItAndRecoveryJogsAway) {
  REQUIRE_HAL();
  HalMachine hal("archi-sim.hal", uniqueName("switch"));
  ASSERT_TRUE(hal.ready()) << hal.log();
  std::string err;
  ASSERT_EQ(ctl({"--name", hal.name(), "enable"}, &err), 0) << err;
  const pid_t mover =
      testing::spawn(NACELLE_CTL_PATH, {"--name", hal.name(), "preset", "archi-paper"},
                     ::testing::TempDir() + hal.name() + "-move.log");
  ASSERT_TRUE(hal.waitState(link::MachineState::kMoving, 2s));
  ASSERT_EQ(hal.halcmd("setp nacelle.drive.2.limit-max FALSE"), 0);
  ASSERT_TRUE(hal.waitState(link::MachineState::kFault, 1s));
  EXPECT_EQ(std::string(hal.status().fault), "drive 2: its max-end limit switch opened");
  EXPECT_EQ(hal.getp("nacelle.drive.2.amp-enable"), "FALSE");
  testing::waitExit(mover, 5s);
  ASSERT_EQ(ctl({"--name", hal.name(), "reset"}, &err), 0) << err;
  EXPECT_EQ(ctl({"--name", hal.name(), "enable"}, &err), 1);
  EXPECT_NE(err.find("enable in limit recovery"), std::string::npos) << err;
  EXPECT_EQ(ctl({"--name", hal.name(), "enable", "--recovery"}, &err), 0) << err;
  // Drive 2 towards its max end: refused by the jog's stop; away from it: it goes.
  EXPECT_EQ(
      ctl({"--name", hal.name(), "jog", "--axis", "2", "--velocity", "-0.01", "--time", "0.3"},
          &err),
      0)
      << err;
  ASSERT_EQ(hal.halcmd("setp nacelle.drive.2.limit-max TRUE"), 0);
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(hal.status().recovery, 0u) << "switch closed: recovery over";
}

TEST(HalMachine, ALabBringsARobotUpNotHomedThenHomedThenCommissioningThenThePapersMove) {
  REQUIRE_HAL();
  const std::string name = uniqueName("bringup");
  // Incremental encoders and a first power-up: the robot (simulated behind the pins, at the
  // paper's start) is assumed at another reference pose until homed, at 10 % of its limits.
  std::string text =
      testing::readFile(std::string(NACELLE_SOURCE_DIR) + "/resources/robots/archi.yaml");
  const std::size_t at = text.find("  backend: sim\n");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 15,
              "  homing: reference-pose\n"
              "  reference_pose: {value: [1.0, -0.52, 1.4], unit: \"m, m, rad\", source: assumed}\n"
              "  commissioning: {value: 0.1, unit: \"1\", source: assumed}\n");
  const std::string config = ::testing::TempDir() + name + ".yaml";
  { std::ofstream(config) << text; }
  HalMachine hal("archi-sim.hal", name, {"--config", config});
  ASSERT_TRUE(hal.ready()) << hal.log();
  std::string err, out;
  // Not homed: said, moves refused, Cartesian jogs refused, a slow drive jog runs.
  ASSERT_EQ(ctl({"--name", name, "status"}, &err, &out), 0) << err;
  EXPECT_NE(out.find("NOT HOMED"), std::string::npos) << out;
  ASSERT_EQ(ctl({"--name", name, "enable"}, &err), 0) << err;
  EXPECT_EQ(ctl({"--name", name, "preset", "archi-paper"}, &err), 1);
  EXPECT_NE(err.find("not homed"), std::string::npos) << err;
  EXPECT_EQ(
      ctl({"--name", name, "jog", "--axis", "x", "--velocity", "0.01", "--time", "0.1"}, &err), 1);
  EXPECT_EQ(
      ctl({"--name", name, "jog", "--axis", "1", "--velocity", "0.01", "--time", "0.2"}, &err), 0)
      << err;
  // Home at the fixture, the drives off: the estimate is the robot's true pose.
  ASSERT_EQ(ctl({"--name", name, "disable"}, &err), 0) << err;
  ASSERT_EQ(ctl({"--name", name, "home", "--pose", "0.95,-0.5,1.5707963"}, &err, &out), 0) << err;
  EXPECT_NE(out.find("drive offsets moved by"), std::string::npos) << out;
  std::this_thread::sleep_for(50ms);
  link::Status s = hal.status();
  EXPECT_EQ(s.homed, 1u);
  EXPECT_NEAR(s.pose[0], 0.95, 3e-3) << "the drive 1 jog moved it a little";
  // Commissioning mode: the command pins never exceed 10 % of 750 N during a jog.
  ASSERT_EQ(ctl({"--name", name, "enable"}, &err), 0) << err;
  {
    const link::LinkMonitor monitor(name);
    link::TelemetryReader telemetry = monitor.telemetry(true);
    EXPECT_EQ(ctl({"--name", name, "jog", "--axis", "y", "--velocity", "0.2", "--time", "0.3"},
                  &err, &out),
              0)
        << err;
    EXPECT_NE(err.find("commissioning: jog speed clamped"), std::string::npos) << out << err;
    const telemetry::ChannelReader<telemetry::ArchiRecord> record(monitor.channels());
    link::TelemetrySample sample;
    double peak = 0.0;
    int samples = 0;
    while (telemetry.next(sample)) {
      ++samples;
      for (const double f : record.read(sample).applied) peak = std::max(peak, std::abs(f));
    }
    EXPECT_GT(samples, 100);
    EXPECT_LE(peak, 75.0 + 1e-9) << "N on a command pin in commissioning mode";
  }
  EXPECT_EQ(ctl({"--name", name, "preset", "archi-paper"}, &err), 1) << "no moves yet";
  // Out of the mode, the paper's move.
  ASSERT_EQ(ctl({"--name", name, "commissioning", "off"}, &err), 0) << err;
  EXPECT_EQ(ctl({"--name", name, "preset", "archi-paper"}, &err, &out), 0) << err << out;
  s = hal.status();
  EXPECT_EQ(s.last_motion_result, 1u) << "done";
  EXPECT_NEAR(s.pose[0], 1.35, 3e-3);
  std::filesystem::remove(config);
}

TEST(HalMachine, DextarCrossesTheSingularityThroughHal) {
  REQUIRE_HAL();
  HalMachine hal("dextar-sim.hal", uniqueName("dextar"));
  ASSERT_TRUE(hal.ready()) << hal.log();
  std::string err, out;
  ASSERT_EQ(ctl({"--name", hal.name(), "enable"}, &err), 0) << err;
  ASSERT_EQ(ctl({"--name", hal.name(), "preset", "dextar-crossing"}, &err, &out), 0) << err << out;
  const link::Status s = hal.status();
  EXPECT_EQ(s.last_motion_result, 1u) << "done: " << out << err;
  EXPECT_NEAR(s.pose[1], 0.15, 2e-3) << "back at P0 after crossing twice";
}

TEST(HalMachine, DextarHomesOnItsSwitchesAndIndexPulsesThroughHalThenMovesToItsReferencePoint) {
  REQUIRE_HAL();
  const std::string name = uniqueName("swhome");
  // The robot rests away from its reference point (0, 0.15), its encoders powered up anywhere;
  // each switch a few degrees above where its motor rests, its index 0.01 rad below the release.
  const config::DextarConfig nominal =
      config::loadDextarConfig(config::defaultRobotConfig("dextar"));
  const five_bar::FiveBarKinematics kinematics(nominal.model);
  five_bar::Joints q0, at_reference;
  ASSERT_TRUE(kinematics.inverse(five_bar::Point(0.02, 0.14), q0));
  ASSERT_TRUE(kinematics.inverse(five_bar::Point(0.0, 0.15), at_reference));
  const double switch_at[2] = {q0[0] + 0.05, q0[1] + 0.04};
  const double index_at[2] = {switch_at[0] - 0.01, switch_at[1] - 0.01};
  const double shift[2] = {0.37, -0.52};
  char text[512];
  std::snprintf(text, sizeof text,
                "  homing: switches\n"
                "  home_switch_position: {value: [%.9f, %.9f], unit: rad, source: assumed}\n"
                "  home_search_velocity: {value: [0.2, 0.2], unit: rad/s, source: assumed}\n"
                "  home_use_index: true\n",
                index_at[0], index_at[1]);
  std::string yaml =
      testing::readFile(std::string(NACELLE_SOURCE_DIR) + "/resources/robots/dextar.yaml");
  const std::size_t backend = yaml.find("  backend: sim\n");
  ASSERT_NE(backend, std::string::npos);
  yaml.insert(backend + 15, text);
  const std::string config = ::testing::TempDir() + name + ".yaml";
  { std::ofstream(config) << yaml; }
  std::string hal_text =
      testing::readFile(std::string(NACELLE_SOURCE_DIR) + "/resources/hal/dextar-sim.hal");
  const std::string load = "robot=dextar config=$(NACELLE_CONFIG)";
  const std::size_t load_at = hal_text.find(load);
  ASSERT_NE(load_at, std::string::npos);
  hal_text.insert(load_at + load.size(), " home=0.02,0.14");
  const std::size_t start_at = hal_text.rfind("\nstart");
  ASSERT_NE(start_at, std::string::npos);
  std::string setps;
  for (int i = 0; i < 2; ++i) {
    const std::string motor = "nacelle_sim_robot.motor." + std::to_string(i + 1);
    setps += "setp " + motor + ".home-switch-at " + std::to_string(switch_at[i]) + "\n";
    setps += "setp " + motor + ".index-at " + std::to_string(index_at[i]) + "\n";
    setps += "setp " + motor + ".encoder-shift " + std::to_string(shift[i]) + "\n";
  }
  hal_text.insert(start_at + 1, setps);
  const std::string hal_file = ::testing::TempDir() + name + ".hal";
  { std::ofstream(hal_file) << hal_text; }

  HalMachine hal(hal_file, name, {"--config", config});
  ASSERT_TRUE(hal.ready()) << hal.log();
  link::Status s = hal.status();
  EXPECT_EQ(s.homed, 0u);
  EXPECT_EQ(s.homing, link::HomingMethod::kSwitches);
  std::string err, out;
  EXPECT_EQ(ctl({"--name", name, "preset", "dextar-crossing"}, &err), 1);
  ASSERT_EQ(ctl({"--name", name, "enable"}, &err), 0) << err;
  EXPECT_EQ(ctl({"--name", name, "preset", "dextar-crossing"}, &err), 1);
  EXPECT_NE(err.find("home --switches"), std::string::npos) << err;
  ASSERT_EQ(ctl({"--name", name, "home", "--switches"}, &err, &out), 0) << err << out;
  EXPECT_NE(out.find("homed on the switches"), std::string::npos) << out;
  s = hal.status();
  EXPECT_EQ(s.homed, 1u);
  EXPECT_EQ(s.state, link::MachineState::kEnabled) << s.fault;
  EXPECT_NEAR(s.pose[0], 0.0, 1e-3) << "the final move to the reference point";
  EXPECT_NEAR(s.pose[1], 0.15, 1e-3);
  // In truth too: past its index each simulated encoder reads the true angle less the index's.
  for (int i = 0; i < 2; ++i) {
    const std::string motor = "nacelle_sim_robot.motor." + std::to_string(i + 1);
    EXPECT_EQ(hal.getp(motor + ".index-enable"), "FALSE") << "the index came and cleared it";
    const double reads = std::strtod(hal.getp(motor + ".angle").c_str(), nullptr);
    EXPECT_NEAR(reads + index_at[i], at_reference[i], 2e-3) << "motor " << i + 1;
  }
  // The crossing, now that it is homed.
  EXPECT_EQ(ctl({"--name", name, "preset", "dextar-crossing"}, &err, &out), 0) << err << out;
  std::filesystem::remove(config);
  std::filesystem::remove(hal_file);
}

TEST(HalMachine, BadLoadsFailWithTheirReasonAndLeaveNothing) {
  REQUIRE_HAL();
  const std::string name = uniqueName("bad");
  const std::string dir = ::testing::TempDir() + name;
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& file, const std::string& text) {
    std::FILE* f = std::fopen((dir + "/" + file).c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    return dir + "/" + file;
  };
  const std::string unknown =
      write("unknown.hal", "loadrt nacelle robot=scara name=$(NACELLE_NAME)\n");
  const std::string missing = write(
      "missing.hal", "loadrt nacelle robot=archi name=$(NACELLE_NAME) config=/no/such.yaml\n");
  for (const auto& [file, reason] :
       {std::pair{unknown, std::string("'scara' is not a robot of Nacelle's")},
        std::pair{missing, std::string("/no/such.yaml")}}) {
    const std::string log = ::testing::TempDir() + name + ".log";
    const pid_t pid = testing::spawn(NACELLE_HAL_PATH, {"--name", name, file}, log);
    EXPECT_EQ(testing::waitExit(pid, 20s), 2) << testing::readFile(log);
    EXPECT_NE(testing::readFile(log).find(reason), std::string::npos) << testing::readFile(log);
    EXPECT_FALSE(std::filesystem::exists("/dev/shm/nacelle-" + name)) << "no segment left";
  }
}

// A lab's identification through its HAL: nacelle-ctl identify against nacelle-hal running
// archi-sim.hal, whose simulated robot (nacelle_sim_robot, the same config) has a truth of its
// own. One period each: what a test can wait for.
TEST(HalMachine, IdentifiesArchiThroughArchiSimHal) {
  REQUIRE_HAL();
  const std::string name = uniqueName("identify");
  const std::string config = ::testing::TempDir() + name + ".yaml";
  ASSERT_TRUE(testing::writeConfigWithPlant(
      NACELLE_SOURCE_DIR, "archi",
      "  plant:\n"
      "    masses:\n"
      "      carriage_mass: {value: [3.2, 3.3, 2.95, 3.45], unit: kg, source: assumed}\n"
      "      nacelle_mass: {value: 1.7, unit: kg, source: assumed}\n"
      "      arm_mass: {value: 0.3, unit: kg, source: assumed}\n"
      "    friction:\n"
      "      viscous: {value: [7.5, 8.5, 9.5, 8], unit: N*s/m, source: assumed}\n"
      "      coulomb: {value: [6.5, 5.5, 6, 7], unit: N, source: assumed}\n",
      config));
  HalMachine hal("archi-sim.hal", name, {"--config", config});
  ASSERT_TRUE(hal.ready()) << hal.log();
  std::string err, out;
  ASSERT_EQ(ctl({"--name", name, "enable"}, &err), 0) << err;
  const std::string dir = ::testing::TempDir() + name + "-out";
  ASSERT_EQ(ctl({"--name", name, "identify", "--config", config, "--out", dir, "--periods", "1",
                 "--validation-periods", "1", "--approach-speed", "0.25"},
                &err, &out),
            0)
      << err << out;
  std::ifstream file(dir + "/report.json");
  const nlohmann::json report = nlohmann::json::parse(file);
  EXPECT_LE(report["validation"]["rms_error_percent"].get<double>(), 10.0);
  const auto& p = report["parameters"];
  const double carriage[] = {3.2, 3.3, 2.95, 3.45}, viscous[] = {7.5, 8.5, 9.5, 8},
               coulomb[] = {6.5, 5.5, 6, 7};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(p["masses.carriage_mass"]["identified"][i].get<double>(), carriage[i],
                0.02 * carriage[i])
        << i;
    EXPECT_NEAR(p["friction.viscous"]["identified"][i].get<double>(), viscous[i], 0.02 * viscous[i])
        << i;
    EXPECT_NEAR(p["friction.coulomb"]["identified"][i].get<double>(), coulomb[i], 0.02 * coulomb[i])
        << i;
  }
  EXPECT_NEAR(p["masses.nacelle_mass"]["identified"].get<double>(), 1.7, 0.02 * 1.7);
  EXPECT_LE(p["masses.nacelle_mass"]["sigma_percent"].get<double>(), 10.0);
  // The recordings are kept, every cycle of the runs: 5 s and 3.7 s at 2 kHz.
  const auto rows = [](const std::string& csv) {
    std::ifstream in(csv);
    int n = -1;
    for (std::string line; std::getline(in, line);) ++n;
    return n;
  };
  EXPECT_NEAR(rows(dir + "/excitation.csv"), 10000, 2);
  EXPECT_NEAR(rows(dir + "/validation.csv"), 7400, 2);
  // A config nacelle-rt starts on, saying who identified it.
  const std::string identified = testing::readFile(dir + "/identified.yaml");
  EXPECT_NE(identified.find("source: identified"), std::string::npos);
  EXPECT_NE(identified.find("nacelle-ctl identify"), std::string::npos);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(config);
}

}  // namespace
}  // namespace nacelle
