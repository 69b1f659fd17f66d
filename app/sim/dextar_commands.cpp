// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/dextar_commands.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "config/config_error.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "experiment/dextar_crossing_experiment.hpp"
#include "plots/crossing_figures.hpp"
#include "sim/json_output.hpp"
#include "sim/number_list.hpp"
#include "sim/output_options.hpp"
#include "sim/progress.hpp"
#include "units/angles.hpp"

namespace nacelle::sim {
namespace {

using nlohmann::json;

struct DextarOptions {
  std::string config;
  std::string loop;  ///< "", "rigid" or "compliant"
  double stiffness_scale = 1.0;
  std::string tracker = "coasting";
  OutputOptions output;
};

void addDextarOptions(CLI::App& command, DextarOptions& o, const std::string& csv_help) {
  command.add_option("--config", o.config,
                     "Robot configuration file (default: resources/robots/dextar.yaml)");
  command.add_option("--loop", o.loop,
                     "rigid: rigid links; compliant: each distal chain a spring of the "
                     "configuration's stiffness budget (default: the file's "
                     "simulation.compliant_loop)");
  command
      .add_option("--stiffness-scale", o.stiffness_scale,
                  "Multiply the budget's chain stiffness k_eff by this (0.01 to 100)")
      ->default_val(1.0);
  command
      .add_option("--tracker", o.tracker,
                  "Assembly-mode tracking across the singular line: coasting (nacelle-rt's: "
                  "momentum while the forward kinematics is ambiguous) or velocity (the "
                  "nearest branch to a velocity prediction only, nacelle-rt's before coasting; the "
                  "stretched-loop reading kept, for comparison)")
      ->default_val("coasting");
  addOutputOptions(command, o.output, csv_help);
}

config::DextarConfig loadDextar(const std::string& file) {
  try {
    return config::loadDextarConfig(file.empty() ? config::defaultRobotConfig("dextar")
                                                 : std::filesystem::path(file));
  } catch (const config::ConfigError& e) {
    throw UsageError(std::string("robot configuration: ") + e.what());
  }
}

/// The configuration with --loop and --stiffness-scale applied to its plant.
config::DextarConfig loadDextar(const DextarOptions& o) {
  config::DextarConfig config = loadDextar(o.config);
  if (!o.loop.empty() && o.loop != "rigid" && o.loop != "compliant")
    throw UsageError("--loop: expected rigid or compliant, got '" + o.loop + "'");
  if (!(o.stiffness_scale >= 0.01 && o.stiffness_scale <= 100.0))
    throw UsageError("--stiffness-scale: expected 0.01 to 100, got " +
                     std::to_string(o.stiffness_scale));
  if (!o.loop.empty()) config.compliant_loop = o.loop == "compliant";
  if (o.tracker != "coasting" && o.tracker != "velocity")
    throw UsageError("--tracker: expected coasting or velocity, got '" + o.tracker + "'");
  if (o.tracker == "velocity") config.control.mode_zone_half_width = 0.0;
  if (o.stiffness_scale != 1.0 && !config.compliant_loop)
    throw UsageError("--stiffness-scale: the loop is rigid (add --loop compliant)");
  config.loop_stiffness *= o.stiffness_scale;
  config.plant.loop_stiffness = config.compliant_loop ? config.loop_stiffness : 0.0;
  return config;
}

json loopJson(const config::DextarConfig& config) {
  return {{"compliant", config.compliant_loop},
          {"tracker", config.control.mode_zone_half_width > 0.0 ? "coasting" : "velocity"},
          {"stiffness", config.compliant_loop ? json(config.loop_stiffness) : json(nullptr)}};
}

json summaryJson(const experiment::CrossingSummary& m) {
  return {{"crossed", m.crossed},
          {"assembly_mode_changes", m.assembly_mode_changes},
          {"max_joint_error_deg", m.max_joint_error_deg},
          {"final_joint_error_deg", m.final_joint_error_deg},
          {"max_position_error_mm", m.max_position_error_mm},
          {"saturated_ms", m.saturated_ms},
          {"max_abs_torque", m.max_abs_torque},
          {"min_abs_delta", m.min_abs_delta},
          {"crossing_speed", m.crossing_speed},
          {"mode_estimate_errors", m.mode_estimate_errors},
          {"mode_tracking_matched", m.mode_tracking_matched},
          {"longest_mode_mismatch_ms", m.longest_mode_mismatch_ms},
          {"min_line_distance_mm", m.min_line_distance_mm},
          {"min_line_distance_estimate_mm", m.min_line_distance_estimate_mm},
          {"max_estimate_error_mm", m.max_estimate_error_mm},
          {"max_chain_compression", m.max_chain_compression},
          {"plant_healthy", m.plant_healthy}};
}

void writeCrossingCsv(const std::filesystem::path& file, const experiment::CrossingRun& run) {
  std::ofstream out(file);
  if (!out) throw UsageError("--csv: cannot write '" + file.string() + "'");
  out << "time,x_desired,y_desired,x,y,x_estimate,y_estimate,q1_desired,q2_desired,q1,q2,"
         "error_q1_deg,error_q2_deg,torque1,torque2,applied1,applied2,delta,delta_estimate,"
         "sigma,assembly_mode,assembly_mode_estimate,saturated,line_distance_mm,"
         "line_distance_estimate_mm,tension1,tension2,coasting\n";
  char line[512];
  for (const experiment::CrossingSample& s : run.samples) {
    std::snprintf(line, sizeof line,
                  "%.4f,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.5g,%.5g,%.5g,%.5g,"
                  "%.5g,%.5g,%.6g,%.6g,%.5g,%d,%d,%d,%.5g,%.5g,%.5g,%.5g,%d\n",
                  s.time, s.desired.x(), s.desired.y(), s.actual.x(), s.actual.y(), s.estimate.x(),
                  s.estimate.y(), s.q_desired[0], s.q_desired[1], s.q[0], s.q[1],
                  units::degrees(s.error[0]), units::degrees(s.error[1]), s.torque[0], s.torque[1],
                  s.applied[0], s.applied[1], s.delta, s.delta_estimate, s.sigma, s.assembly_mode,
                  s.assembly_mode_estimate, s.saturated ? 1 : 0, 1e3 * s.line_distance,
                  1e3 * s.line_distance_estimate, s.chain_tension[0], s.chain_tension[1],
                  s.coasting ? 1 : 0);
    out << line;
  }
  if (!out.flush()) throw UsageError("--csv: cannot write '" + file.string() + "'");
}

// ---- run dextar-crossing --------------------------------------------------------------------

struct CrossingOptions {
  DextarOptions dextar;
  std::string eta = "0,0";
};

void runCrossingCommand(const CrossingOptions& o) {
  const config::DextarConfig config = loadDextar(o.dextar);
  const std::vector<double> eta = parseNumberList(o.eta, 2, "--eta");
  for (double e : eta)
    if (std::abs(e) > config.control.torque_limit)
      throw UsageError("--eta: " + std::to_string(e) + " N*m is beyond the torque limit of " +
                       std::to_string(static_cast<int>(config.control.torque_limit)) + " N*m");
  const auto& out = o.dextar.output;
  const auto [csv_dir, plots_dir] = prepareOutput(out);

  experiment::CrossingSettings settings;
  settings.eta = five_bar::Joints(eta[0], eta[1]);
  const auto start = std::chrono::steady_clock::now();
  const experiment::CrossingRun run =
      experiment::runCrossing(config.model, config.control, config.plant, settings);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double simulated = static_cast<double>(run.samples.size()) / config.control.rate;
  if (!csv_dir.empty()) writeCrossingCsv(csv_dir / "dextar-crossing.csv", run);
  if (!plots_dir.empty()) {
    OffscreenGui gui;
    try {
      ui::writeCrossingFigures(plots_dir, "dextar-crossing", run, config.control.torque_limit);
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string("--plots: ") + e.what());
    }
  }
  const experiment::CrossingSummary& m = run.summary;
  if (out.json) {
    json j = summaryJson(m);
    j["eta"] = toJson(settings.eta);
    j["mismatch"] = config.mismatch;
    j["loop"] = loopJson(config);
    j["realtime_factor"] = simulated / std::max(wall, 1e-9);
    std::cout << j.dump() << '\n';
    return;
  }
  std::printf("DexTAR crossing, eta = [%g, %g] N*m, plant mismatch %+.0f %%, %s\n", eta[0], eta[1],
              100.0 * config.mismatch,
              config.compliant_loop
                  ? ("compliant loop, k_eff " +
                     std::to_string(config.loop_stiffness / 1e6).substr(0, 4) + " N/um")
                        .c_str()
                  : "rigid links");
  std::printf("  crossed:                %s (%d assembly-mode changes)\n", m.crossed ? "yes" : "NO",
              m.assembly_mode_changes);
  std::printf("  max joint error:        %.3f deg (final %.3f deg)\n", m.max_joint_error_deg,
              m.final_joint_error_deg);
  std::printf("  max position error:     %.3f mm\n", m.max_position_error_mm);
  std::printf("  saturated:              %.0f ms, max |tau| %.2f N*m (limit %.0f)\n",
              m.saturated_ms, m.max_abs_torque, config.control.torque_limit);
  std::printf("  min |delta|:            %.4f, crossing speed %.3f m/s\n", m.min_abs_delta,
              m.crossing_speed);
  std::printf(
      "  from the singular line: true %.3f mm, estimated %.3f mm (estimate off by up to "
      "%.3f mm)\n",
      m.min_line_distance_mm, m.min_line_distance_estimate_mm, m.max_estimate_error_mm);
  std::printf(
      "  assembly mode tracked:  %s (%d cycles wrong, at most %.0f ms in a row), max "
      "chain compression %.1f N\n",
      m.mode_tracking_matched ? "right throughout" : "WRONG", m.mode_estimate_errors,
      m.longest_mode_mismatch_ms, m.max_chain_compression);
  std::printf("  plant:                  %s\n", m.plant_healthy ? "healthy" : "FAILED");
  std::printf(
      "  paper: eta = 0 crosses and returns; eta = [-2, 2] saturates near t = 0.3 s, "
      "errors grow to about 15 deg\n");
  std::printf("simulated %.0fx faster than real time\n", simulated / std::max(wall, 1e-9));
}

// ---- run dextar-crossing-map ----------------------------------------------------------------

struct MapOptions {
  DextarOptions dextar;
  std::string durations = "0.6,0.7,0.8,1.0,1.2,1.6,2.4,3.2";
  std::string magnitudes = "0,0.5,1,1.5,2,2.5,3,4";
  std::string scales;  ///< the stiffness map: k_eff scales, one row each, at one duration
  double duration = 0.8;
  int jobs = 0;  ///< threads, 0: every core
};

std::string plantDescription(const config::DextarConfig& config) {
  if (!config.compliant_loop) return "rigid links";
  char text[160];
  std::snprintf(text, sizeof text, "compliant loop, k_eff %.3g N/m (the budget's x %.2g)",
                config.loop_stiffness, config.loop_stiffness / config.budget_loop_stiffness);
  return text;
}

std::vector<double> parseAnyList(const std::string& text, const char* what) {
  std::size_t count = 1;
  for (char ch : text) count += ch == ',' ? 1U : 0U;
  return parseNumberList(text, count, what);
}

/// One cell of a crossing map: η's sign and magnitude, the loop's stiffness scale, the
/// crossing's duration.
struct MapCell {
  int sign;
  double scale, duration, magnitude;
  double cost;  ///< simulated time × plant sub-steps, to start the longest first
};

/// The cells in the map's order (sign, scale, duration, magnitude).
std::vector<MapCell> mapCells(const config::DextarConfig& config, const std::vector<double>& scales,
                              const std::vector<double>& durations,
                              const std::vector<double>& magnitudes) {
  std::vector<MapCell> cells;
  for (int sign : {1, -1})
    for (double scale : scales) {
      plant::FiveBarPlantParameters plant = config.plant;
      plant.loop_stiffness *= scale;
      const int substeps =
          plant::FiveBarPlant(config.model, plant, 1.0 / config.control.rate).substeps();
      for (double duration : durations)
        for (double magnitude : magnitudes)
          cells.push_back({sign, scale, duration, magnitude, (duration + 0.2) * substeps});
    }
  return cells;
}

/// Every cell's crossing, on `jobs` threads (0: every core): each is independent, so the map is
/// the same whatever the threads. The first failure stops them all and is thrown.
std::vector<experiment::CrossingSummary> runMapCells(const config::DextarConfig& config,
                                                     const std::vector<MapCell>& cells,
                                                     int jobs_option, const std::string& what) {
  std::vector<experiment::CrossingSummary> results(cells.size());
  // η = 0 is one crossing whatever its sign: a sign −1 cell at magnitude 0 takes the result of
  // its sign +1 twin (same stiffness and duration), which comes first in the map's order.
  std::vector<std::size_t> twin(cells.size(), cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (cells[i].sign < 0 && cells[i].magnitude == 0.0)
      for (std::size_t j = 0; j < i; ++j)
        if (cells[j].sign > 0 && cells[j].magnitude == 0.0 && cells[j].scale == cells[i].scale &&
            cells[j].duration == cells[i].duration)
          twin[i] = j;
  // Longest first: the short cells then fill the threads' tails, instead of one thread
  // finishing the longest alone.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (twin[i] == cells.size()) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&cells](std::size_t a, std::size_t b) {
    return cells[a].cost > cells[b].cost;
  });
  Progress progress(what, order.size());
  std::mutex lock;  // the progress and the first failure
  std::exception_ptr failure;
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < order.size();) {
      try {
        const MapCell& cell = cells[order[i]];
        plant::FiveBarPlantParameters plant = config.plant;
        plant.loop_stiffness *= cell.scale;
        experiment::CrossingSettings settings;
        settings.duration = cell.duration;
        settings.crossing_time = 0.375 * cell.duration;  // the paper's 0.3 s of 0.8 s
        // The paper's η = [−2, 2] is sign +1 at magnitude 2.
        settings.eta = cell.sign * cell.magnitude * five_bar::Joints(-1.0, 1.0);
        results[order[i]] =
            experiment::runCrossing(config.model, config.control, plant, settings).summary;
        const std::lock_guard<std::mutex> guard(lock);
        progress.step();
      } catch (...) {
        const std::lock_guard<std::mutex> guard(lock);
        if (!failure) failure = std::current_exception();
        next = order.size();
        return;
      }
    }
  };
  const unsigned jobs = jobs_option == 0 ? std::max(1u, std::thread::hardware_concurrency())
                                         : static_cast<unsigned>(jobs_option);
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < std::min<std::size_t>(jobs, cells.size()); ++t)
    pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (twin[i] < cells.size()) results[i] = results[twin[i]];
  return results;
}

json mapJson(const config::DextarConfig& config, const ui::CrossingMap& map,
             const std::vector<double>& magnitudes) {
  json rows = json::array();
  for (const ui::CrossingMapRow& row : map.rows) {
    json row_cells = json::array();
    for (std::size_t k = 0; k < row.cells.size(); ++k) {
      json cell = summaryJson(row.cells[k]);
      cell["eta"] = toJson(row.sign * magnitudes[k] * five_bar::Joints(-1.0, 1.0));
      cell["magnitude"] = magnitudes[k];
      row_cells.push_back(cell);
    }
    rows.push_back({{"duration", row.duration},
                    {"crossing_speed", row.crossing_speed},
                    {"stiffness_scale", row.stiffness_scale},
                    {"loop_stiffness", config.compliant_loop
                                           ? json(row.stiffness_scale * config.loop_stiffness)
                                           : json(nullptr)},
                    {"sign", row.sign},
                    {"cells", row_cells}});
  }
  const json result{{"rows", rows},
                    {"eta_direction", {-1.0, 1.0}},
                    {"mismatch", config.mismatch},
                    {"loop", loopJson(config)}};
  return result;
}

void writeMapCsv(const std::filesystem::path& file_name, const ui::CrossingMap& map,
                 const std::vector<double>& magnitudes) {
  std::ofstream file(file_name);
  file << "sign,duration,crossing_speed,stiffness_scale,magnitude,crossed,max_joint_error_deg,"
          "saturated_ms\n";
  for (const ui::CrossingMapRow& row : map.rows)
    for (std::size_t k = 0; k < row.cells.size(); ++k)
      file << row.sign << ',' << row.duration << ',' << row.crossing_speed << ','
           << row.stiffness_scale << ',' << magnitudes[k] << ',' << (row.cells[k].crossed ? 1 : 0)
           << ',' << row.cells[k].max_joint_error_deg << ',' << row.cells[k].saturated_ms << '\n';
  if (!file.flush()) throw UsageError("--csv: cannot write the map CSV");
}

void printMap(const ui::CrossingMap& map, const std::vector<double>& magnitudes,
              bool by_stiffness) {
  std::printf("%s\n", map.subtitle.c_str());
  for (int sign : {1, -1}) {
    std::printf("eta = %s m * [-1, 1] N*m: crossed (max joint error, deg)\n", sign > 0 ? "+" : "-");
    std::printf("%8s %8s |", by_stiffness ? "k x" : "T (s)", "v (m/s)");
    for (double m : magnitudes) std::printf(" %7.2g", m);
    std::printf("\n");
    for (const ui::CrossingMapRow& row : map.rows) {
      if (row.sign != sign) continue;
      std::printf("%8.2f %8.3f |", by_stiffness ? row.stiffness_scale : row.duration,
                  row.crossing_speed);
      for (const experiment::CrossingSummary& c : row.cells)
        std::printf(" %c%6.1f", c.crossed ? ' ' : 'x', c.max_joint_error_deg);
      std::printf("\n");
    }
  }
  std::printf("x: did not cross and come back\n");
}

void runMapCommand(const MapOptions& o) {
  const config::DextarConfig config = loadDextar(o.dextar);
  const bool by_stiffness = !o.scales.empty();
  const std::vector<double> scales =
      by_stiffness ? parseAnyList(o.scales, "--scales") : std::vector<double>{1.0};
  for (double s : scales)
    if (!(s >= 0.01 && s <= 100.0)) throw UsageError("--scales: each must be between 0.01 and 100");
  if (by_stiffness && !config.compliant_loop)
    throw UsageError("--scales: the loop is rigid (the stiffness map needs --loop compliant)");
  if (by_stiffness && !(o.duration >= 0.4 && o.duration <= 20.0))
    throw UsageError("--duration: must be between 0.4 and 20 s");
  const std::vector<double> durations =
      by_stiffness ? std::vector<double>{o.duration} : parseAnyList(o.durations, "--durations");
  const std::vector<double> magnitudes = parseAnyList(o.magnitudes, "--magnitudes");
  for (double d : durations)
    if (!(d >= 0.4 && d <= 20.0))
      throw UsageError("--durations: each must be between 0.4 and 20 s");
  for (double m : magnitudes)
    if (!(m >= 0.0 && m <= config.control.torque_limit))
      throw UsageError("--magnitudes: each must be between 0 and the torque limit");
  const auto& out = o.dextar.output;
  const auto [csv_dir, plots_dir] = prepareOutput(out);

  ui::CrossingMap map;
  map.magnitudes = magnitudes;
  map.rows_by_stiffness = by_stiffness;
  map.subtitle = by_stiffness
                     ? "the paper's crossing (" + std::to_string(o.duration).substr(0, 4) +
                           " s), compliant loop, k_eff scaled from the budget's " +
                           std::to_string(config.loop_stiffness / 1e6).substr(0, 4) + " N/µm"
                     : plantDescription(config);
  const std::string what = by_stiffness ? "dextar-stiffness-map" : "dextar-crossing-map";
  if (o.jobs < 0 || o.jobs > 1024) throw UsageError("--jobs: expected 1 to 1024 (0: every core)");

  // The cells in the map's order (sign, scale, duration, magnitude), run on every core: each
  // is independent, so the map is the same whatever the threads.
  const std::vector<MapCell> cells = mapCells(config, scales, durations, magnitudes);
  const std::vector<experiment::CrossingSummary> results = runMapCells(config, cells, o.jobs, what);
  for (std::size_t first = 0; first < cells.size(); first += magnitudes.size()) {
    ui::CrossingMapRow row;
    row.sign = cells[first].sign;
    row.duration = cells[first].duration;
    row.stiffness_scale = cells[first].scale;
    for (std::size_t k = 0; k < magnitudes.size(); ++k) {
      row.crossing_speed = results[first + k].crossing_speed;
      row.cells.push_back(results[first + k]);
    }
    map.rows.push_back(row);
  }
  const std::string& name = what;
  if (!plots_dir.empty()) {
    OffscreenGui gui;
    try {
      ui::writeCrossingMap(plots_dir / (name + ".png"), map);
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string("--plots: ") + e.what());
    }
  }
  const json result = mapJson(config, map, magnitudes);
  if (!csv_dir.empty()) writeMapCsv(csv_dir / (name + ".csv"), map, magnitudes);
  if (out.json) {
    std::cout << result.dump() << '\n';
    return;
  }
  printMap(map, magnitudes, by_stiffness);
}

/// A crossing map's command: the robot's options, then its rows' (`add_rows`), then the
/// overconstraint magnitudes of its columns and the threads.
template <class AddRows>
void addMapCommand(CLI::App& run, const char* name, const char* description, const char* csv,
                   std::shared_ptr<MapOptions> map, AddRows&& add_rows) {
  CLI::App* command = run.add_subcommand(name, description);
  addDextarOptions(*command, map->dextar, csv);
  add_rows(*command, *map);
  command
      ->add_option("--magnitudes", map->magnitudes,
                   "Overconstraint magnitudes m (N*m), eta = +-m * [-1, 1]")
      ->default_val(map->magnitudes);
  command->add_option("--jobs", map->jobs, "Threads (0, the default: every core)")->default_val(0);
  command->callback([map] { runMapCommand(*map); });
}

}  // namespace

void addDextarRunCommands(CLI::App& run) {
  auto crossing = std::make_shared<CrossingOptions>();
  CLI::App* c = run.add_subcommand(
      "dextar-crossing",
      "The DexTAR paper's crossing: P0 (0, 0.15) -> Pf (0, 0.02) -> P0 in 0.8 s through the "
      "Type 2 singularity at 0.3 s and 0.5 s");
  addDextarOptions(*c, crossing->dextar, "Write the time series to DIR/dextar-crossing.csv");
  c->add_option("--eta", crossing->eta, "Overconstraint E1,E2 (N*m) of eq. 12; 0,0 cancels it")
      ->default_val("0,0");
  c->callback([crossing] { runCrossingCommand(*crossing); });

  addMapCommand(run, "dextar-crossing-map",
                "Crossing margin: trajectory duration (crossing speed) x overconstraint magnitude "
                "and sign, each cell crossed or not with its max joint error",
                "Write the grid to DIR/dextar-crossing-map.csv", std::make_shared<MapOptions>(),
                [](CLI::App& m, MapOptions& map) {
                  m.add_option("--durations", map.durations,
                               "Trajectory durations (s), comma-separated")
                      ->default_val(map.durations);
                });

  auto stiffness = std::make_shared<MapOptions>();
  stiffness->scales = "0.1,0.3,0.5,1,2,3,10";
  addMapCommand(
      run, "dextar-stiffness-map",
      "How much the crossing rides on the loop's one assumed number: k_eff scaled from "
      "the stiffness budget x overconstraint magnitude and sign, at one trajectory "
      "duration",
      "Write the grid to DIR/dextar-stiffness-map.csv", stiffness,
      [](CLI::App& k, MapOptions& map) {
        k.add_option("--scales", map.scales, "k_eff scales (0.01 to 100), comma-separated")
            ->default_val(map.scales);
        k.add_option("--duration", map.duration, "Trajectory duration (s)")->default_val(0.8);
      });
}

}  // namespace nacelle::sim
