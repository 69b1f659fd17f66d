// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/study_engine.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "distribution/min_euclidean_norm.hpp"
#include "distribution/min_infinity_norm.hpp"
#include "distribution/two_arm_like.hpp"
#include "experiment/archi_move_experiment.hpp"
#include "experiment/dextar_crossing_experiment.hpp"
#include "experiment/seeded_draw.hpp"
#include "plant/five_bar_plant.hpp"
#include "robots/archi/archi_workspace.hpp"
#include "trajectory/move_check.hpp"

namespace nacelle::experiment {
// Named, so that the unity build's batches do not mix these helpers with other files'.
namespace study_engine {
namespace {

using distribution::Strategy;

using Draw = SeededDraw;

double scale(const ScaleDraw& d, Draw& draw) {
  // Drawn even when disabled, so turning one on does not change the other's draws.
  const double x = d.distribution == Distribution::kUniform ? draw.uniform(-1.0, 1.0)
                                                            : std::clamp(draw.normal(), -3.0, 3.0);
  return d.enabled ? 1.0 + d.spread * x : 1.0;
}

const char* statusOf(trajectory::MoveFault fault) {
  switch (fault) {
    case trajectory::MoveFault::kNone:
      return "ok";
    case trajectory::MoveFault::kBadRequest:
      return "bad-request";
    case trajectory::MoveFault::kPose:
      return "unreachable";
    case trajectory::MoveFault::kDriveSpeed:
      return "too-fast";
    case trajectory::MoveFault::kDriveForce:
      return "over-force";
  }
  return "refused";
}

/// A CSV field of free text: no separators, quotes or line ends.
std::string field(std::string text) {
  for (char& c : text)
    if (c == ',' || c == '"' || c == '\n' || c == '\r') c = ';';
  return text;
}

/// ",value" with `decimals` places: std::to_chars gives printf's "%.Nf" digits (both round the
/// exact binary value) at a fraction of its cost, which was most of the engine's own time per
/// ARCHI cell (three dozen fields).
void add(std::string& row, int decimals, double value) {
  char text[400];  // the longest fixed form of a double, 1e308 and its decimals
  const std::to_chars_result r =
      std::to_chars(text, text + sizeof text, value, std::chars_format::fixed, decimals);
  row += ',';
  row.append(text, r.ptr);
}

namespace {

/// `names` of a column table, in its order.
std::vector<std::string> namesOf(const std::vector<StudyColumn>& columns) {
  std::vector<std::string> names;
  for (const StudyColumn& c : columns) names.push_back(c.name);
  return names;
}

}  // namespace

const std::vector<StudyColumn>& archiColumnTable() {
  // Units as the rows write them: SI but for the errors (mm, deg) and the offsets (mm). The
  // sample is an index (which draw), the draw itself is the scales, offsets and noise seed.
  static const std::vector<StudyColumn> columns = {
      {"cell", "", "integer", "index"},
      {"group", "", "integer", "index"},
      {"move", "", "integer", "index"},
      {"start_x", "m", "number", "input"},
      {"start_y", "m", "number", "input"},
      {"start_theta", "rad", "number", "input"},
      {"goal_x", "m", "number", "input"},
      {"goal_y", "m", "number", "input"},
      {"goal_theta", "rad", "number", "input"},
      {"duration", "s", "number", "input"},
      {"profile", "", "text", "input"},
      {"sample", "", "integer", "index"},
      {"mass_scale", "", "number", "input"},
      {"inertia_scale", "", "number", "input"},
      {"friction_scale", "", "number", "input"},
      {"offset_mm_1", "mm", "number", "input"},
      {"offset_mm_2", "mm", "number", "input"},
      {"offset_mm_3", "mm", "number", "input"},
      {"offset_mm_4", "mm", "number", "input"},
      {"noise_seed", "", "integer", "input"},
      {"strategy", "", "text", "input"},
      {"preload", "N", "number", "input"},
      {"status", "", "text", "result"},
      {"peak_f1", "N", "number", "result"},
      {"peak_f2", "N", "number", "result"},
      {"peak_f3", "N", "number", "result"},
      {"peak_f4", "N", "number", "result"},
      {"peak", "N", "number", "result"},
      {"rms_f1", "N", "number", "result"},
      {"rms_f2", "N", "number", "result"},
      {"rms_f3", "N", "number", "result"},
      {"rms_f4", "N", "number", "result"},
      {"rms", "N", "number", "result"},
      {"margin", "N", "number", "result"},
      {"saturated_cycles", "", "integer", "result"},
      {"max_error_xy_mm", "mm", "number", "result"},
      {"max_error_theta_deg", "deg", "number", "result"},
      {"max_true_error_xy_mm", "mm", "number", "result"},
      {"final_error_xy_mm", "mm", "number", "result"},
      {"peak_vs_min2", "", "number", "result"},
      {"detail", "", "text", "result"},
  };
  return columns;
}

const std::vector<StudyColumn>& dextarColumnTable() {
  static const std::vector<StudyColumn> columns = {
      {"cell", "", "integer", "index"},
      {"duration", "s", "number", "input"},
      {"crossing_speed", "m/s", "number", "result"},
      {"magnitude", "N·m", "number", "input"},
      {"sign", "", "integer", "input"},
      {"eta1", "N·m", "number", "input"},
      {"eta2", "N·m", "number", "input"},
      {"stiffness_scale", "", "number", "input"},
      {"loop_stiffness", "N/m", "number", "input"},  // "rigid" where the loop is rigid
      {"tracker", "", "text", "input"},
      {"crossed", "", "boolean", "result"},
      {"mode_changes", "", "integer", "result"},
      {"max_joint_error_deg", "deg", "number", "result"},
      {"final_joint_error_deg", "deg", "number", "result"},
      {"max_position_error_mm", "mm", "number", "result"},
      {"saturated_ms", "ms", "number", "result"},
      {"max_abs_torque", "N·m", "number", "result"},
      {"max_estimate_error_mm", "mm", "number", "result"},
      {"mode_estimate_errors", "", "integer", "result"},
      {"longest_mode_mismatch_ms", "ms", "number", "result"},
      {"max_chain_compression", "N", "number", "result"},
      {"plant_healthy", "", "boolean", "result"},
  };
  return columns;
}

const std::vector<std::string>& archiColumns() {
  static const std::vector<std::string> names = namesOf(archiColumnTable());
  return names;
}

std::vector<std::string> split(const std::string& row) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = row.find(',', start);
    out.push_back(row.substr(start, comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

/// ",value" in the shortest text that reads back as the same double: a swept value as the
/// design made it, so that a reused cell's key matches exactly.
void addExact(std::string& row, double value) {
  char text[32];
  const std::to_chars_result r = std::to_chars(text, text + sizeof text, value);
  row += ',';
  row.append(text, r.ptr);
}

/// `value` in its shortest exact text, for messages.
std::string exact(double value) {
  std::string text;
  addExact(text, value);
  return text.substr(1);
}

/// The swept values of `point` as the row's last columns.
void addSweep(std::string& row, const std::vector<double>& point) {
  for (const double v : point) addExact(row, v);
}

/// The study setting `key`'s value at `point`, or `otherwise` when it is not swept.
double settingAt(const StudySweep& sweep, const std::vector<double>& point, const char* key,
                 double otherwise) {
  for (std::size_t d = 0; d < sweep.parameters.size(); ++d)
    if (sweep.parameters[d].key == key) return point[d];
  return otherwise;
}

class ArchiStudy final : public StudyEngine {
 public:
  ArchiStudy(const StudySpec& spec, std::vector<ArchiStudySetup> at_points);
  std::size_t groups() const override { return groups_; }
  std::size_t cellsPerGroup() const override { return cells_.size(); }
  std::string runGroup(std::size_t group) const override;
  std::vector<std::string> templateRows(std::size_t group) const override;
  double groupCost(std::size_t group) const override;

 private:
  struct CellKind {
    distribution::Strategy strategy;
    double preload;
  };
  /// What every cell of a group shares: the sweep point, the move, its timing, the plant
  /// drawn for it.
  struct GroupCase {
    std::size_t point = 0, move = 0, sample = 0;
    double duration = 0.0, accel_fraction = 1.0 / 3.0;
    trajectory::ProfileKind profile{};
    plant::ArchiPlantSettings plant;
  };
  /// A cell's outcome: its status, why (when it did not run), its figures' columns.
  struct CellResult {
    std::string status, detail, figures;
    double peak = 0.0;
  };
  GroupCase groupCase(std::size_t group) const;
  /// `min2`, `min_inf`: the group's (two-arm is the cell's own, by its preload).
  CellResult runCell(const CellKind& kind, const GroupCase& c,
                     const trajectory::CartesianMove& path, const archi::ArchiDynamics& dynamics,
                     const distribution::ForceDistribution& min2,
                     const distribution::ForceDistribution& min_inf,
                     experiment::MoveRun& run) const;
  /// The figures' columns of a move that ran (peaks, RMS, margin, errors).
  std::string figures(const experiment::MoveRun& run, const ArchiStudySetup& config) const;
  std::string row(std::size_t cell, std::size_t group, const GroupCase& c, const CellKind& kind,
                  const CellResult& result, double min2_peak) const;
  StudySpec spec_;
  std::vector<std::vector<double>> points_;  ///< the sweep's values, by point
  std::vector<ArchiStudySetup> configs_;     ///< the configuration at each point
  std::vector<archi::Pose> starts_, goals_;  ///< by move
  std::vector<CellKind> cells_;
  std::size_t base_groups_ = 0;  ///< groups at one sweep point
  std::size_t groups_ = 0;
};

class DextarStudy final : public StudyEngine {
 public:
  DextarStudy(const StudySpec& spec, std::vector<DextarStudySetup> at_points);
  std::size_t groups() const override { return groups_; }
  std::size_t cellsPerGroup() const override { return 1; }
  std::string runGroup(std::size_t group) const override;
  std::vector<std::string> templateRows(std::size_t group) const override;
  double groupCost(std::size_t group) const override;

 private:
  struct Cell {
    std::size_t point = 0, scale_index = 0;
    std::string tracker;
    double scale, duration, magnitude;
    int sign;
  };
  Cell cell(std::size_t group) const;
  /// The row of `group`; its results empty without `summary` (a template).
  std::string row(std::size_t group, const Cell& c,
                  const experiment::CrossingSummary* summary) const;
  StudySpec spec_;
  std::vector<std::vector<double>> points_;
  std::vector<DextarStudySetup> configs_;  ///< at each point, its loop as the study says
  std::size_t base_groups_ = 0, groups_ = 0;
  std::vector<std::vector<int>> substeps_;  ///< the plant's sub-steps by point and scale
};

}  // namespace
}  // namespace study_engine

std::vector<StudyColumn> studyColumns(const StudySpec& spec) {
  std::vector<StudyColumn> columns =
      spec.robot == "dextar" ? study_engine::dextarColumnTable() : study_engine::archiColumnTable();
  for (const SweepParameter& p : spec.sweep.parameters)
    columns.push_back({p.key, p.unit == "1" ? "" : p.unit, "number", "input"});
  return columns;
}

std::string studyHeader(const StudySpec& spec) {
  std::string h;
  for (const StudyColumn& c : studyColumns(spec)) h += (h.empty() ? "" : ",") + c.name;
  return h + "\n";
}

std::string cellKey(const std::vector<StudyColumn>& columns,
                    const std::vector<std::string>& fields) {
  std::vector<std::pair<std::string, std::string>> inputs;
  for (std::size_t i = 0; i < columns.size() && i < fields.size(); ++i)
    if (columns[i].role == "input") inputs.emplace_back(columns[i].name, fields[i]);
  std::sort(inputs.begin(), inputs.end());
  std::string key;
  for (const auto& [name, value] : inputs) key += name + "=" + value + "\x1f";
  return key;
}

std::string cellKeyOfRow(const std::vector<StudyColumn>& columns, const std::string& row) {
  return cellKey(columns, study_engine::split(!row.empty() && row.back() == '\n'
                                                  ? row.substr(0, row.size() - 1)
                                                  : row));
}

ReusableCells::ReusableCells(std::vector<StudyColumn> columns,
                             const std::map<std::size_t, std::string>& rows)
    : columns_(std::move(columns)) {
  for (std::size_t i = 0; i < columns_.size(); ++i) column_index_.emplace(columns_[i].name, i);
  for (const auto& [index, row] : rows) {
    std::string line = row.substr(0, row.size() - 1);  // its newline
    rows_.emplace(cellKey(columns_, study_engine::split(line)), std::move(line));
  }
}

std::string ReusableCells::reuse(const std::vector<StudyColumn>& columns,
                                 const std::vector<std::string>& fields) const {
  const auto found = rows_.find(cellKey(columns, fields));
  if (found == rows_.end()) return {};
  const std::vector<std::string> earlier = study_engine::split(found->second);
  std::string row;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    std::string value = i < fields.size() ? fields[i] : std::string();
    if (columns[i].role == "result") {
      // By name, not place: the earlier study's columns may sit elsewhere (another sweep).
      const auto at = column_index_.find(columns[i].name);
      value = at != column_index_.end() && at->second < earlier.size() ? earlier[at->second]
                                                                       : std::string();
    }
    row += (i == 0 ? "" : ",") + value;
  }
  return row + "\n";
}

std::string StudyEngine::reusedRows(std::size_t group, const std::vector<StudyColumn>& columns,
                                    const ReusableCells& earlier) const {
  std::string rows;
  for (const std::string& templ : templateRows(group)) {
    const std::string row =
        earlier.reuse(columns, study_engine::split(templ.substr(0, templ.size() - 1)));
    if (row.empty()) return {};
    rows += row;
  }
  return rows;
}

using namespace study_engine;

ArchiStudy::ArchiStudy(const StudySpec& spec, std::vector<ArchiStudySetup> at_points)
    : spec_(spec), points_(sweepPoints(spec.sweep)), configs_(std::move(at_points)) {
  if (configs_.size() != points_.size())
    throw StudyError("study: the robot is given at " + std::to_string(configs_.size()) +
                     " points of a sweep of " + std::to_string(points_.size()));
  const ArchiStudySetup& config = configs_.front();
  if (!spec.pairs.empty()) {
    for (const auto& [from, to] : spec.pairs) {
      starts_.push_back(from);
      goals_.push_back(to);
    }
  } else if (spec.random) {
    // Goals drawn in the box until one passes the workspace check with the soft stroke limits
    // nacelle-rt uses: "reachable" as the machine means it (the first sweep point's robot).
    // The draws are the study seed's alone, made once, so every shard sees the same moves.
    const archi::ArchiWorkspace workspace(config.model);
    const trajectory::MoveCheckOptions check;
    Draw draw(mix(spec.seed ^ 0x6D6F766573ull));  // "moves"
    const long attempts = 1000L * spec.random_count;
    for (long a = 0; a < attempts && goals_.size() < static_cast<std::size_t>(spec.random_count);
         ++a) {
      const archi::Pose goal(draw.uniform(spec.box_x[0], spec.box_x[1]),
                             draw.uniform(spec.box_y[0], spec.box_y[1]),
                             draw.uniform(spec.box_theta[0], spec.box_theta[1]));
      if (workspace.check(goal, check.stroke_margin).ok()) goals_.push_back(goal);
    }
    if (goals_.size() < static_cast<std::size_t>(spec.random_count))
      throw StudyError("study: moves.random: found only " + std::to_string(goals_.size()) +
                       " reachable goals in " + std::to_string(attempts) +
                       " draws in the box: move the box into the workspace");
  } else {
    for (int ix = 0; ix < spec.grid_x.count; ++ix)
      for (int iy = 0; iy < spec.grid_y.count; ++iy)
        for (const double theta : spec.grid_theta)
          goals_.emplace_back(spec.grid_x.at(ix), spec.grid_y.at(iy), theta);
  }
  if (starts_.empty()) starts_.assign(goals_.size(), spec.start);
  // Preload changes two-arm alone: min-2 and min-inf run once per case, two-arm per preload.
  for (const Strategy s : spec.strategies) {
    if (s == Strategy::kTwoArmLike) {
      for (const double p : spec.preloads) cells_.push_back({s, p});
    } else {
      cells_.push_back({s, 0.0});
    }
  }
  base_groups_ = goals_.size() * spec.durations.size() * spec.profiles.size() *
                 static_cast<std::size_t>(spec.samples);
  groups_ = base_groups_ * points_.size();
  // A swept sine-ramp that accelerates in less than a control period is a step the controller
  // cannot follow (as run move refuses it).
  for (std::size_t n = 0;
       n < points_.size() && settingAt(spec.sweep, points_[n], "accel_fraction", -1.0) > 0.0; ++n) {
    const double fraction = settingAt(spec.sweep, points_[n], "accel_fraction", 1.0 / 3.0);
    for (const double d : spec.durations)
      if (fraction * d < 1.0 / configs_[n].control.rate)
        throw StudyError("study: sweep: accel_fraction " + exact(fraction) + " of a " + exact(d) +
                         " s move accelerates in less than a control period (" +
                         exact(1e3 / configs_[n].control.rate) + " ms)");
  }
}

double ArchiStudy::groupCost(std::size_t group) const {
  // The plant's sub-steps are the same for every case: the move's duration decides.
  const std::size_t samples = static_cast<std::size_t>(spec_.samples);
  const std::size_t base = group % base_groups_;
  return spec_.durations[(base / samples / spec_.profiles.size()) % spec_.durations.size()] *
         configs_[group / base_groups_].plant.substeps;
}

ArchiStudy::GroupCase ArchiStudy::groupCase(std::size_t group) const {
  // Group index = point · (groups at a point) + base, base = ((move · durations + duration) ·
  // profiles + profile) · samples + sample.
  GroupCase c;
  c.point = group / base_groups_;
  const std::size_t base = group % base_groups_;
  const std::size_t samples = static_cast<std::size_t>(spec_.samples);
  c.sample = base % samples;
  const std::size_t profile_index = (base / samples) % spec_.profiles.size();
  const std::size_t duration_index =
      (base / samples / spec_.profiles.size()) % spec_.durations.size();
  c.move = base / samples / spec_.profiles.size() / spec_.durations.size();
  c.duration = spec_.durations[duration_index];
  c.profile = spec_.profiles[profile_index];
  c.accel_fraction = settingAt(spec_.sweep, points_[c.point], "accel_fraction", 1.0 / 3.0);
  // One plant draw for the whole group: every strategy of a case drives the same robot, so
  // their peaks compare strategies, not draws. The same draws at every sweep point (by the
  // base index), so that points differ by their values, not by their draws.
  Draw draw(mix(spec_.seed ^ mix(base)));
  c.plant = configs_[c.point].plant;
  c.plant.mass_scale = scale(spec_.mass, draw);
  c.plant.friction_scale = scale(spec_.friction, draw);
  c.plant.noise_seed = static_cast<unsigned>(draw.uniform() * 4294967295.0) | 1u;
  // Drawn after the first three, so that studies without them keep their draws.
  c.plant.inertia_scale = scale(spec_.inertia, draw);
  for (int i = 0; i < archi::kDriveCount; ++i)
    c.plant.drive_offsets[i] += scale(spec_.offsets, draw) - 1.0;  // spread in m around 0
  return c;
}

ArchiStudy::CellResult ArchiStudy::runCell(const CellKind& kind, const GroupCase& c,
                                           const trajectory::CartesianMove& path,
                                           const archi::ArchiDynamics& dynamics,
                                           const distribution::ForceDistribution& min2,
                                           const distribution::ForceDistribution& min_inf,
                                           experiment::MoveRun& run) const {
  CellResult cell;
  const ArchiStudySetup& config = configs_[c.point];
  const distribution::TwoArmLike two_arm(kind.preload);
  const distribution::ForceDistribution* by_strategy[] = {&two_arm, &min2, &min_inf};
  const trajectory::MoveVerdict verdict =
      trajectory::checkMove(path, dynamics, *by_strategy[static_cast<int>(kind.strategy)]);
  cell.status = statusOf(verdict.fault);
  if (!verdict.ok()) {
    cell.detail = field(trajectory::describe(verdict));
    return cell;
  }
  control::ArchiControlSettings control = config.control;
  control.preload = kind.preload;
  experiment::MoveExperimentSettings settings;
  settings.strategy = kind.strategy;
  settings.all_strategies = false;  // a cell's figures are its applied forces alone
  experiment::runArchiMove(config.model, control, c.plant, path, settings, run);
  if (!run.summary.plant_healthy || run.samples.empty()) {
    cell.status = "plant-fault";
    cell.detail = "the simulated robot left its reachable set";
    return cell;
  }
  cell.figures = figures(run, config);
  cell.peak = run.summary.peak_force;
  return cell;
}

std::string ArchiStudy::figures(const experiment::MoveRun& run,
                                const ArchiStudySetup& config) const {
  const experiment::MoveSummary& m = run.summary;
  const auto limit = [&](int i) {
    return config.model.drives[static_cast<std::size_t>(i)].max_force;
  };
  long saturated = 0;
  for (const experiment::MoveSample& s : run.samples) {
    bool over = false;
    for (int i = 0; i < 4; ++i) over = over || std::abs(s.applied[i]) > limit(i);
    saturated += over ? 1 : 0;
  }
  double margin = 1e300;
  for (int i = 0; i < 4; ++i) margin = std::min(margin, limit(i) - m.peak_force_per_drive[i]);
  std::string f;
  for (int i = 0; i < 4; ++i) add(f, 3, m.peak_force_per_drive[i]);
  add(f, 3, m.peak_force);
  for (int i = 0; i < 4; ++i) add(f, 3, m.rms_force_per_drive[i]);
  add(f, 3, m.rms_force);
  add(f, 3, margin);
  f += "," + std::to_string(saturated);
  add(f, 4, std::max(m.max_error_x_mm, m.max_error_y_mm));
  add(f, 4, m.max_error_theta_deg);
  add(f, 4, m.max_true_error_xy_mm);
  add(f, 4, m.final_error_xy_mm);
  return f;
}

/// The columns between a cell's status and its detail: its figures and peak_vs_min2, empty
/// for a cell that did not run.
std::size_t archiFigureColumns() {
  const std::vector<std::string>& names = archiColumns();
  const auto status = std::find(names.begin(), names.end(), "status");
  const auto detail = std::find(names.begin(), names.end(), "detail");
  return static_cast<std::size_t>(detail - status - 1);
}

std::string ArchiStudy::row(std::size_t cell, std::size_t group, const GroupCase& c,
                            const CellKind& kind, const CellResult& result,
                            double min2_peak) const {
  const archi::Pose& start = starts_[c.move];
  const archi::Pose& goal = goals_[c.move];
  std::string row =
      std::to_string(cell) + "," + std::to_string(group) + "," + std::to_string(c.move);
  add(row, 6, start.x());
  add(row, 6, start.y());
  add(row, 6, start.z());
  add(row, 6, goal.x());
  add(row, 6, goal.y());
  add(row, 6, goal.z());
  add(row, 6, c.duration);
  row += "," + std::string(trajectory::profileName(c.profile)) + "," + std::to_string(c.sample);
  add(row, 6, c.plant.mass_scale);
  add(row, 6, c.plant.inertia_scale);
  add(row, 6, c.plant.friction_scale);
  for (int i = 0; i < archi::kDriveCount; ++i) add(row, 4, 1e3 * c.plant.drive_offsets[i]);
  row += "," + std::to_string(c.plant.noise_seed);
  row += "," + std::string(distribution::strategyName(kind.strategy));
  add(row, 3, kind.preload);
  row += "," + result.status;
  if (result.figures.empty()) {
    static const std::size_t empty_columns = archiFigureColumns();
    row += std::string(empty_columns, ',');
  } else {
    row += result.figures;
    if (min2_peak > 0.0)
      add(row, 4, result.peak / min2_peak);
    else
      row += ',';
  }
  row += "," + result.detail;
  addSweep(row, points_[c.point]);
  return row + "\n";
}

std::string ArchiStudy::runGroup(std::size_t group) const {
  // Each thread's sample buffer, reused across its cells: fresh memory costs a page fault per
  // 4 KiB, more than the simulation of those samples.
  thread_local experiment::MoveRun run;
  const GroupCase c = groupCase(group);
  const trajectory::CartesianMove path(
      starts_[c.move], goals_[c.move],
      trajectory::MotionProfile(c.profile, c.duration, c.accel_fraction));
  const archi::ArchiDynamics dynamics(configs_[c.point].model);
  const distribution::MinEuclideanNorm min2;
  const distribution::MinInfinityNorm min_inf;
  std::vector<CellResult> out(cells_.size());
  double min2_peak = -1.0;
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    out[k] = runCell(cells_[k], c, path, dynamics, min2, min_inf, run);
    if (!out[k].figures.empty() && cells_[k].strategy == Strategy::kMinEuclideanNorm)
      min2_peak = out[k].peak;
  }
  std::string rows;
  for (std::size_t k = 0; k < cells_.size(); ++k)
    rows += row(group * cells_.size() + k, group, c, cells_[k], out[k], min2_peak);
  return rows;
}

std::vector<std::string> ArchiStudy::templateRows(std::size_t group) const {
  const GroupCase c = groupCase(group);
  std::vector<std::string> rows;
  for (std::size_t k = 0; k < cells_.size(); ++k)
    rows.push_back(row(group * cells_.size() + k, group, c, cells_[k], CellResult{}, -1.0));
  return rows;
}

DextarStudy::DextarStudy(const StudySpec& spec, std::vector<DextarStudySetup> at_points)
    : spec_(spec), points_(sweepPoints(spec.sweep)), configs_(std::move(at_points)) {
  if (configs_.size() != points_.size())
    throw StudyError("study: the robot is given at " + std::to_string(configs_.size()) +
                     " points of a sweep of " + std::to_string(points_.size()));
  for (DextarStudySetup& config : configs_) {
    if (!spec.loop.empty()) config.compliant_loop = spec.loop == "compliant";
    for (const double s : spec.stiffness_scales)
      if (s != 1.0 && !config.compliant_loop)
        throw StudyError(
            "study: stiffness_scales: the robot configuration's loop is rigid (add "
            "loop: compliant)");
    for (const double m : spec.eta_magnitudes)
      if (m > config.control.torque_limit)
        throw StudyError("study: eta.magnitudes: " + std::to_string(m) +
                         " N·m is beyond the torque limit");
    std::vector<int> substeps;
    for (const double s : spec.stiffness_scales) {
      plant::FiveBarPlantParameters plant = config.plant;
      plant.loop_stiffness = config.compliant_loop ? config.loop_stiffness * s : 0.0;
      substeps.push_back(
          plant::FiveBarPlant(config.model, plant, 1.0 / config.control.rate).substeps());
    }
    substeps_.push_back(std::move(substeps));
  }
  base_groups_ = spec.durations.size() * spec.eta_magnitudes.size() * spec.eta_signs.size() *
                 spec.stiffness_scales.size() * spec.trackers.size();
  groups_ = base_groups_ * points_.size();
}

DextarStudy::Cell DextarStudy::cell(std::size_t group) const {
  // Index = point · (cells at a point) + (((duration · magnitudes + magnitude) · signs + sign)
  // · scales + scale) · trackers + tracker: the crossing map's rows and columns, innermost the
  // tracker.
  Cell c;
  c.point = group / base_groups_;
  std::size_t rest = group % base_groups_;
  const auto next = [&rest](std::size_t count) {
    const std::size_t i = rest % count;
    rest /= count;
    return i;
  };
  c.tracker = spec_.trackers[next(spec_.trackers.size())];
  c.scale_index = next(spec_.stiffness_scales.size());
  c.scale = spec_.stiffness_scales[c.scale_index];
  c.sign = spec_.eta_signs[next(spec_.eta_signs.size())];
  c.magnitude = spec_.eta_magnitudes[next(spec_.eta_magnitudes.size())];
  c.duration = spec_.durations[next(spec_.durations.size())];
  return c;
}

double DextarStudy::groupCost(std::size_t group) const {
  const Cell c = cell(group);                                     // (the tracker costs nothing)
  return (c.duration + 0.2) * substeps_[c.point][c.scale_index];  // 0.2 s: the settle time
}

std::string DextarStudy::row(std::size_t group, const Cell& c,
                             const experiment::CrossingSummary* summary) const {
  const DextarStudySetup& config = configs_[c.point];
  const five_bar::Joints eta = c.sign * c.magnitude * five_bar::Joints(-1.0, 1.0);
  std::string row = std::to_string(group);
  add(row, 6, c.duration);
  if (summary)
    add(row, 6, summary->crossing_speed);
  else
    row += ',';
  add(row, 6, c.magnitude);
  row += "," + std::to_string(c.sign);
  // + 0.0: η of magnitude 0 is (−0, 0) by the sign; a table says 0.
  add(row, 6, eta[0] + 0.0);
  add(row, 6, eta[1] + 0.0);
  add(row, 6, c.scale);
  if (config.compliant_loop) {
    add(row, 1, config.loop_stiffness * c.scale);
  } else {
    row += ",rigid";
  }
  row += "," + c.tracker;
  if (summary) {
    const experiment::CrossingSummary& m = *summary;
    row += std::string(",") + (m.crossed ? "true" : "false") + "," +
           std::to_string(m.assembly_mode_changes);
    add(row, 4, m.max_joint_error_deg);
    add(row, 4, m.final_joint_error_deg);
    add(row, 4, m.max_position_error_mm);
    add(row, 1, m.saturated_ms);
    add(row, 4, m.max_abs_torque);
    add(row, 4, m.max_estimate_error_mm);
    row += "," + std::to_string(m.mode_estimate_errors);
    add(row, 1, m.longest_mode_mismatch_ms);
    add(row, 3, m.max_chain_compression);
    row += std::string(",") + (m.plant_healthy ? "true" : "false");
  } else {
    row += std::string(12, ',');  // crossed … plant_healthy
  }
  addSweep(row, points_[c.point]);
  return row + "\n";
}

std::string DextarStudy::runGroup(std::size_t group) const {
  const Cell c = cell(group);
  const DextarStudySetup& config = configs_[c.point];
  // As run dextar-crossing-map and dextar-stiffness-map set a cell up.
  control::FiveBarControlSettings control = config.control;
  if (c.tracker == "velocity") control.mode_zone_half_width = 0.0;
  plant::FiveBarPlantParameters plant = config.plant;
  plant.loop_stiffness = config.compliant_loop ? config.loop_stiffness * c.scale : 0.0;
  experiment::CrossingSettings settings;
  settings.duration = c.duration;
  settings.crossing_time = 0.375 * c.duration;  // the paper's 0.3 s of 0.8 s
  settings.eta = c.sign * c.magnitude * five_bar::Joints(-1.0, 1.0);
  const experiment::CrossingRun run =
      experiment::runCrossing(config.model, control, plant, settings);
  return row(group, c, &run.summary);
}

std::vector<std::string> DextarStudy::templateRows(std::size_t group) const {
  return {row(group, cell(group), nullptr)};
}

std::unique_ptr<StudyEngine> makeArchiStudy(const StudySpec& spec,
                                            std::vector<ArchiStudySetup> at_points) {
  return std::make_unique<study_engine::ArchiStudy>(spec, std::move(at_points));
}

std::unique_ptr<StudyEngine> makeDextarStudy(const StudySpec& spec,
                                             std::vector<DextarStudySetup> at_points) {
  return std::make_unique<study_engine::DextarStudy>(spec, std::move(at_points));
}

std::vector<std::string> splitCellRow(const std::string& row) {
  return study_engine::split(row);
}

std::string studyHash(const std::string& study_text, const std::string& config_text) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  const auto feed = [&h](const std::string& text) {
    for (const char c : text) {
      h ^= static_cast<unsigned char>(c);
      h *= 0x100000001B3ull;
    }
    h ^= 0xFF;  // a separator no text byte run can imitate at the boundary
    h *= 0x100000001B3ull;
  };
  feed("nacelle-study 1");
  feed(study_text);
  feed(config_text);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

}  // namespace nacelle::experiment
