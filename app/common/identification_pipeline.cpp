// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/identification_pipeline.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>

#include "common/identification_output.hpp"
#include "plant/archi_plant.hpp"

namespace nacelle::identify {
namespace {

namespace id = identification;

std::string list(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

/// The design must be within every limit and excite well enough.
template <class Design>
void admit(const Design& design, const char* what) {
  if (!design.feasible)
    throw CannotIdentify(std::string("no ") + what + " within the limits: " + design.problem);
  if (!(design.condition_number <= kMaxConditionNumber))
    throw CannotIdentify(std::string("the best ") + what + "'s condition number is " +
                         std::to_string(design.condition_number) + ", above " +
                         std::to_string(kMaxConditionNumber));
}

/// The excitation's design (`validation`: the validation run's, another seed), the periods
/// the run asks for, checked as the pipeline needs it.
template <class Options, class Designer>
auto design(const IdentifyRun& run, bool validation, Options options, const Designer& designer) {
  const int periods = validation ? run.validation_periods : run.periods;
  if (periods > 0) options.periods = periods;
  // A recording shorter than this is refused after the run: say so before anything moves.
  constexpr double kShortest = 2.0;
  if (options.period * options.periods < kShortest) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "the %s would last %.1f s (%d period%s of %g s): a recording needs %g s at "
                  "least; ask for more periods",
                  validation ? "validation run" : "excitation", options.period * options.periods,
                  options.periods, options.periods == 1 ? "" : "s", options.period, kShortest);
    throw CannotIdentify(text);
  }
  const auto result = designer(options, validation ? run.seed + 7919u : run.seed);
  if (!validation)
    admit(result, "excitation");
  else if (!result.feasible)
    throw CannotIdentify("no validation run within the limits: " + result.problem);
  return result;
}

template <class Solution, class Name>
void refuseUnseen(const Solution& solution, int count, const Name& name) {
  std::vector<std::string> unseen;
  for (int p = 0; p < count; ++p)
    if (!solution.base[static_cast<std::size_t>(p)]) unseen.push_back(name(p));
  throw CannotIdentify("the run's condition number is " +
                       std::to_string(solution.condition_number) +
                       " and it cannot tell apart: " + list(unseen));
}

void writeOrThrow(const std::function<void()>& write) {
  try {
    write();
  } catch (const CannotWrite& e) {
    throw CannotIdentify(std::string("--out: ") + e.what());
  }
}

}  // namespace

std::string todayUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[16];
  std::strftime(text, sizeof text, "%Y-%m-%d", &utc);
  return text;
}

id::ArchiExcitationOptions archiValidationOptions() {
  id::ArchiExcitationOptions o;
  o.period = 3.7;
  o.periods = 2;
  o.starts = 2;
  o.evaluations = 150;
  return o;
}

id::FiveBarExcitationOptions fiveBarValidationOptions() {
  id::FiveBarExcitationOptions o;
  o.period = 0.8;
  o.periods = 5;
  o.starts = 2;
  o.evaluations = 150;
  return o;
}

id::ArchiExcitationDesign designArchi(const archi::ArchiModel& model, const IdentifyRun& run,
                                      bool validation) {
  id::ArchiExcitationOptions o =
      validation ? archiValidationOptions() : id::ArchiExcitationOptions{};
  return design(run, validation, o, [&](const id::ArchiExcitationOptions& options, unsigned seed) {
    return id::designArchiExcitation(model, options, seed);
  });
}

id::FiveBarExcitationDesign designFiveBar(const config::DextarConfig& c, const IdentifyRun& run,
                                          bool validation) {
  id::FiveBarExcitationOptions o =
      validation ? fiveBarValidationOptions() : id::FiveBarExcitationOptions{};
  return design(run, validation, o,
                [&](const id::FiveBarExcitationOptions& options, unsigned seed) {
                  return id::designFiveBarExcitation(c.model, c.control, options, seed);
                });
}

std::string runText(const IdentifyRun& run, int periods, double period) {
  char text[64];
  std::snprintf(text, sizeof text, ", %d period%s of %g s", periods, periods == 1 ? "" : "s",
                period);
  return run.command + text;
}

namespace {

/// The validation figure's channels: each row of the regression by its group.
void splitChannels(const Eigen::MatrixXd& regressor, const Eigen::VectorXd& measured,
                   const Eigen::VectorXi& group, const Eigen::VectorXd& theta, Solved& out) {
  const Eigen::VectorXd predicted = regressor * theta;
  out.measured.assign(out.channels.size(), {});
  out.predicted.assign(out.channels.size(), {});
  for (Eigen::Index r = 0; r < measured.size(); ++r) {
    const auto g = static_cast<std::size_t>(group[r]);
    if (g >= out.channels.size()) continue;
    out.measured[g].push_back(measured[r]);
    out.predicted[g].push_back(predicted[r]);
  }
}

}  // namespace

Solved solveArchi(const config::ArchiConfig& c, const id::ArchiRecording& excitation,
                  const id::ArchiRecording& validation) {
  const id::ArchiIdentification result = id::identifyArchi(c.model, excitation);
  if (result.outcome == id::ArchiIdentificationOutcome::kBadRecording)
    throw CannotIdentify("the recording was refused: " + result.problem);
  if (result.outcome != id::ArchiIdentificationOutcome::kIdentified)
    refuseUnseen(result.solution, id::kArchiParameterCount, id::parameterName);
  Solved out;
  out.keys = archiConfigKeys(c.model, result);
  if (const std::vector<std::string> wrong = unphysical(out.keys); !wrong.empty())
    throw CannotIdentify("identified values without physical sense (not written): " + list(wrong));
  // Validation on a run the fit never saw: another seed, another period.
  const id::ArchiRegression check = id::archiRegression(c.model, validation);
  if (!check.problem.empty())
    throw CannotIdentify("the validation run was refused: " + check.problem);
  out.condition_number = result.solution.condition_number;
  out.equations = result.samples;
  out.validation_error = id::predictionErrorPercent(check, result.identified.vector());
  out.nominal_error = id::predictionErrorPercent(check, result.nominal.vector());
  out.channels = {"x (N)", "y (N)", "θ (N·m)"};
  splitChannels(check.regressor, check.measured, check.row_group, result.identified.vector(), out);
  char line[160];
  for (int p = 0; p < id::kArchiParameterCount; ++p) {
    std::snprintf(line, sizeof line, "  %-20s nominal %10.4f  identified %10.4f  %%sigma %6.2f\n",
                  id::parameterName(p).c_str(), result.nominal.vector()[p],
                  result.identified.vector()[p], result.solution.sigma_percent[p]);
    out.table += line;
  }
  return out;
}

Solved solveFiveBar(const config::DextarConfig& c, const id::FiveBarRecording& excitation,
                    const id::FiveBarRecording& validation) {
  const id::FiveBarParameterVector nominal = id::fiveBarParameters(c.control);
  const id::FiveBarIdentification result = id::identifyFiveBar(c.model, nominal, excitation);
  if (result.outcome == id::FiveBarIdentificationOutcome::kBadRecording)
    throw CannotIdentify("the recording was refused: " + result.problem);
  if (result.outcome != id::FiveBarIdentificationOutcome::kIdentified)
    refuseUnseen(result.solution, id::kFiveBarParameterCount, id::fiveBarParameterName);
  Solved out;
  out.keys = dextarConfigKeys(result);
  if (const std::vector<std::string> wrong = unphysicalDextar(out.keys); !wrong.empty())
    throw CannotIdentify("identified values without physical sense (not written): " + list(wrong));
  const id::FiveBarRegression check = id::fiveBarRegression(c.model, validation);
  if (!check.problem.empty())
    throw CannotIdentify("the validation run was refused: " + check.problem);
  out.condition_number = result.solution.condition_number;
  out.equations = result.samples;
  out.excluded = result.excluded;
  out.validation_error = id::predictionErrorPercent(check, result.identified);
  out.nominal_error = id::predictionErrorPercent(check, result.nominal);
  out.channels = {"motor 1 (N·m)", "motor 2 (N·m)"};
  splitChannels(check.regressor, check.measured, check.row_group, result.identified, out);
  char line[160];
  for (int p = 0; p < id::kFiveBarParameterCount; ++p) {
    if (result.held_at_zero[static_cast<std::size_t>(p)])
      std::snprintf(line, sizeof line,
                    "  %-18s nominal %9.5f  identified %9.5f  (held at 0: the fit put it below)\n",
                    id::fiveBarParameterName(p).c_str(), result.nominal[p], result.identified[p]);
    else
      std::snprintf(line, sizeof line, "  %-18s nominal %9.5f  identified %9.5f  %%sigma %6.2f\n",
                    id::fiveBarParameterName(p).c_str(), result.nominal[p], result.identified[p],
                    result.solution.sigma_percent[p]);
    out.table += line;
  }
  return out;
}

void writeArchiFiles(const Solved& solved, const config::ArchiConfig& c,
                     const std::filesystem::path& config_file,
                     const std::filesystem::path& config_out,
                     const std::filesystem::path& report_out, const IdentifyRun& run,
                     const std::string& run_text, const std::vector<double>& offsets) {
  writeOrThrow([&] {
    writeIdentifiedConfig(config_file, config_out, solved.keys, plant::plantTruth(c.model, c.plant),
                          run.date, run_text, run.program);
    writeReport(report_out, solved.condition_number, solved.keys, solved.validation_error, offsets);
  });
}

void writeFiveBarFiles(const Solved& solved, const config::DextarConfig& c,
                       const std::filesystem::path& config_file,
                       const std::filesystem::path& config_out,
                       const std::filesystem::path& report_out, const IdentifyRun& run,
                       const std::string& run_text) {
  writeOrThrow([&] {
    writeIdentifiedDextarConfig(config_file, config_out, solved.keys, c.plant, run.date, run_text,
                                run.program);
    writeReport(report_out, solved.condition_number, solved.keys, solved.validation_error);
  });
}

void identifyArchiRobot(const config::ArchiConfig& c, const std::filesystem::path& config_file,
                        const std::filesystem::path& dir, const IdentifyRun& run,
                        const ArchiRecorder& record, const std::vector<double>& offsets) {
  // Both designed and checked before anything moves.
  const id::ArchiExcitationDesign design = designArchi(c.model, run, false);
  const id::ArchiExcitationDesign validation = designArchi(c.model, run, true);
  const id::ArchiRecording excitation_run = record(design.excitation, "excitation");
  const Solved solved =
      solveArchi(c, excitation_run, record(validation.excitation, "validation run"));
  writeArchiFiles(solved, c, config_file, dir / "identified.yaml", dir / "report.json", run,
                  runText(run, design.excitation.periods, design.excitation.period), offsets);
  std::printf("excitation: condition number %.1f (designed %.1f), %d samples fitted\n%s",
              solved.condition_number, design.condition_number, solved.equations,
              solved.table.c_str());
  std::printf("validation: RMS error of the predicted forces %.2f %% (nominal model %.2f %%)\n",
              solved.validation_error, solved.nominal_error);
  std::printf("wrote %s and %s\n", (dir / "identified.yaml").c_str(),
              (dir / "report.json").c_str());
}

void identifyDextarRobot(const config::DextarConfig& c, const std::filesystem::path& config_file,
                         const std::filesystem::path& dir, const IdentifyRun& run,
                         const FiveBarRecorder& record) {
  const id::FiveBarExcitationDesign design = designFiveBar(c, run, false);
  const id::FiveBarExcitationDesign validation = designFiveBar(c, run, true);
  const id::FiveBarRecording excitation_run = record(design.excitation, "excitation");
  const id::FiveBarRecording validation_run = record(validation.excitation, "validation run");
  const Solved solved = solveFiveBar(c, excitation_run, validation_run);
  writeFiveBarFiles(solved, c, config_file, dir / "identified.yaml", dir / "report.json", run,
                    runText(run, design.excitation.periods, design.excitation.period));
  std::printf(
      "excitation: condition number %.1f (designed %.1f), %d equations fitted, %d samples "
      "in the singular zone left out\n%s",
      solved.condition_number, design.condition_number, solved.equations, solved.excluded,
      solved.table.c_str());
  std::printf("validation: RMS error of the predicted torques %.2f %% (nominal model %.2f %%)\n",
              solved.validation_error, solved.nominal_error);
  std::printf("wrote %s and %s\n", (dir / "identified.yaml").c_str(),
              (dir / "report.json").c_str());
}

}  // namespace nacelle::identify
