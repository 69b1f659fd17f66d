// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/dextar_identify.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include "config/resource_paths.hpp"
#include "experiment/dextar_identification_run.hpp"
#include "identification/five_bar_excitation.hpp"
#include "identification/five_bar_identification.hpp"
#include "sim/identification_output.hpp"
#include "sim/number_list.hpp"
#include "sim/output_options.hpp"

namespace nacelle::sim {
namespace {

namespace id = identification;

/// The designed excitation's condition number a run must reach (issue 35), as for ARCHI.
constexpr double kMaxConditionNumber = 100.0;

[[noreturn]] void cannotIdentify(const std::string& why) {
  std::fprintf(stderr, "nacelle-sim identify: cannot identify: %s\n", why.c_str());
  throw ExitCode{3};
}

id::FiveBarRecording record(const config::DextarConfig& c, const id::FiveBarExcitation& e,
                            const char* what) {
  const experiment::DextarIdentificationRun run =
      experiment::runDextarExcitation(c.model, c.control, c.plant, e);
  if (!run.plant_healthy) cannotIdentify(std::string("the plant failed during the ") + what);
  if (!run.mode_kept)
    cannotIdentify(std::string("the ") + what + " changed the assembly mode (it came too close " +
                   "to the Type 2 singularity)");
  return run.recording;
}

/// The identification in the config's model: keys, one list per motor and the platform mass.
std::vector<IdentifiedKey> dextarConfigKeys(const id::FiveBarIdentification& r) {
  const auto& s = r.solution;
  const auto motors = [&](const std::string& key, const std::string& unit, int first) {
    IdentifiedKey k{key, unit, true, {}, {}, {}, {}};
    for (int i = 0; i < 2; ++i) {
      const int p = first + i;
      k.nominal.push_back(r.nominal[p]);
      k.identified.push_back(s.value[p]);
      k.sigma_percent.push_back(s.sigma_percent[p]);
      k.base.push_back(s.base[static_cast<std::size_t>(p)]);
    }
    return k;
  };
  std::vector<IdentifiedKey> keys;
  keys.push_back(motors("model.motor_inertia", "kg*m^2", id::kMotorInertia));
  keys.push_back(motors("model.coulomb", "N*m", id::kMotorCoulomb));
  keys.push_back(motors("model.viscous", "N*m*s/rad", id::kMotorViscous));
  keys.push_back({"model.platform_mass",
                  "kg",
                  false,
                  {r.nominal[id::kPlatformMass]},
                  {s.value[id::kPlatformMass]},
                  {s.sigma_percent[id::kPlatformMass]},
                  {s.base[static_cast<std::size_t>(id::kPlatformMass)]}});
  return keys;
}

/// Masses and inertias above zero, frictions not below it (the paper's motors have no
/// viscous friction: an identified 0 is a finding, a negative one is not physics).
std::vector<std::string> unphysicalDextar(const std::vector<IdentifiedKey>& keys) {
  std::vector<std::string> out;
  for (const IdentifiedKey& k : keys) {
    const bool friction = k.key == "model.coulomb" || k.key == "model.viscous";
    for (std::size_t i = 0; i < k.identified.size(); ++i)
      if (friction ? !(k.identified[i] >= 0.0) : !(k.identified[i] > 0.0))
        out.push_back(k.key + (k.per_drive ? "[" + std::to_string(i) + "]" : "") + " = " +
                      std::to_string(k.identified[i]) + " " + k.unit);
  }
  return out;
}

}  // namespace

void runDextarIdentify(const RobotOptions& robot, const std::filesystem::path& dir, unsigned seed,
                       const std::string& date) {
  const config::DextarConfig c = loadDextarRobot(robot);
  const std::filesystem::path config_file = robot.config.empty()
                                                ? config::defaultRobotConfig("dextar")
                                                : std::filesystem::path(robot.config);
  // Designed and checked before anything moves.
  const id::FiveBarExcitationOptions options;
  const id::FiveBarExcitationDesign design =
      id::designFiveBarExcitation(c.model, c.control, options, seed);
  if (!design.feasible) cannotIdentify("no excitation within the limits: " + design.problem);
  if (!(design.condition_number <= kMaxConditionNumber))
    cannotIdentify("the best excitation's condition number is " +
                   std::to_string(design.condition_number) + ", above " +
                   std::to_string(kMaxConditionNumber));
  const id::FiveBarParameterVector nominal = id::fiveBarParameters(c.control);
  const id::FiveBarIdentification result =
      id::identifyFiveBar(c.model, nominal, record(c, design.excitation, "excitation"));
  if (result.outcome == id::FiveBarIdentificationOutcome::kBadRecording)
    cannotIdentify("the recording was refused: " + result.problem);
  if (result.outcome != id::FiveBarIdentificationOutcome::kIdentified) {
    std::string unseen;
    for (int p = 0; p < id::kFiveBarParameterCount; ++p)
      if (!result.solution.base[static_cast<std::size_t>(p)])
        unseen += (unseen.empty() ? "" : ", ") + id::fiveBarParameterName(p);
    cannotIdentify("the run's condition number is " +
                   std::to_string(result.solution.condition_number) +
                   " and it cannot tell apart: " + unseen);
  }
  const std::vector<IdentifiedKey> keys = dextarConfigKeys(result);
  const std::vector<std::string> wrong = unphysicalDextar(keys);
  if (!wrong.empty()) {
    std::string list;
    for (const std::string& w : wrong) list += (list.empty() ? "" : ", ") + w;
    cannotIdentify("identified values without physical sense (not written): " + list);
  }
  // Validation on a run the fit never saw: another seed, another period.
  id::FiveBarExcitationOptions validation_options;
  validation_options.period = 0.8;
  validation_options.periods = 5;
  validation_options.starts = 2;
  validation_options.evaluations = 150;
  const id::FiveBarExcitationDesign validation =
      id::designFiveBarExcitation(c.model, c.control, validation_options, seed + 7919u);
  if (!validation.feasible)
    cannotIdentify("no validation run within the limits: " + validation.problem);
  const id::FiveBarRegression check =
      id::fiveBarRegression(c.model, record(c, validation.excitation, "validation run"));
  if (!check.problem.empty()) cannotIdentify("the validation run was refused: " + check.problem);
  const double error = id::predictionErrorPercent(check, result.identified);
  const double nominal_error = id::predictionErrorPercent(check, result.nominal);

  char run[96];
  std::snprintf(run, sizeof run,
                "nacelle-sim identify --robot dextar --seed %u, %d periods of %g s", seed,
                design.excitation.periods, design.excitation.period);
  writeIdentifiedDextarConfig(config_file, dir / "identified.yaml", keys, c.plant, date, run);
  writeReport(dir / "report.json", result.solution.condition_number, keys, error);
  std::printf(
      "excitation: condition number %.1f (designed %.1f), %d equations fitted, %d samples "
      "in the singular zone left out\n",
      result.solution.condition_number, design.condition_number, result.samples, result.excluded);
  for (int p = 0; p < id::kFiveBarParameterCount; ++p)
    if (result.held_at_zero[static_cast<std::size_t>(p)])
      std::printf("  %-18s nominal %9.5f  identified %9.5f  (held at 0: the fit put it below)\n",
                  id::fiveBarParameterName(p).c_str(), result.nominal[p], result.identified[p]);
    else
      std::printf("  %-18s nominal %9.5f  identified %9.5f  %%sigma %6.2f\n",
                  id::fiveBarParameterName(p).c_str(), result.nominal[p], result.identified[p],
                  result.solution.sigma_percent[p]);
  std::printf("validation: RMS error of the predicted torques %.2f %% (nominal model %.2f %%)\n",
              error, nominal_error);
  std::printf("wrote %s and %s\n", (dir / "identified.yaml").c_str(),
              (dir / "report.json").c_str());
}

}  // namespace nacelle::sim
