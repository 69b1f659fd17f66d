#include "sim/dextar_commands.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "config/config_error.hpp"
#include "config/dextar_config.hpp"
#include "config/resource_paths.hpp"
#include "experiment/dextar_crossing_experiment.hpp"
#include "plots/crossing_figures.hpp"
#include "sim/json_output.hpp"
#include "sim/number_list.hpp"
#include "sim/output_options.hpp"

namespace nacelle::sim {
namespace {

using nlohmann::json;

struct DextarOptions {
  std::string config;
  OutputOptions output;
};

void addDextarOptions(CLI::App& command, DextarOptions& o, const std::string& csv_help) {
  command.add_option("--config", o.config,
                     "Robot configuration file (default: resources/robots/dextar.yaml)");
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
          {"plant_healthy", m.plant_healthy}};
}

void writeCrossingCsv(const std::filesystem::path& file, const experiment::CrossingRun& run) {
  std::ofstream out(file);
  if (!out) throw UsageError("--csv: cannot write '" + file.string() + "'");
  out << "time,x_desired,y_desired,x,y,x_estimate,y_estimate,q1_desired,q2_desired,q1,q2,"
         "error_q1_deg,error_q2_deg,torque1,torque2,applied1,applied2,delta,delta_estimate,"
         "sigma,assembly_mode,assembly_mode_estimate,saturated\n";
  char line[512];
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  for (const experiment::CrossingSample& s : run.samples) {
    std::snprintf(line, sizeof line,
                  "%.4f,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.5g,%.5g,%.5g,%.5g,"
                  "%.5g,%.5g,%.6g,%.6g,%.5g,%d,%d,%d\n",
                  s.time, s.desired.x(), s.desired.y(), s.actual.x(), s.actual.y(), s.estimate.x(),
                  s.estimate.y(), s.q_desired[0], s.q_desired[1], s.q[0], s.q[1], kDeg * s.error[0],
                  kDeg * s.error[1], s.torque[0], s.torque[1], s.applied[0], s.applied[1], s.delta,
                  s.delta_estimate, s.sigma, s.assembly_mode, s.assembly_mode_estimate,
                  s.saturated ? 1 : 0);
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
  const config::DextarConfig config = loadDextar(o.dextar.config);
  const std::vector<double> eta = parseNumberList(o.eta, 2, "--eta");
  for (double e : eta)
    if (std::abs(e) > config.control.torque_limit)
      throw UsageError("--eta: " + std::to_string(e) + " N*m is beyond the torque limit of " +
                       std::to_string(static_cast<int>(config.control.torque_limit)) + " N*m");
  const auto& out = o.dextar.output;
  const std::filesystem::path csv_dir =
      out.csv_dir.empty() ? std::filesystem::path() : prepareDir(out.csv_dir, "--csv");
  const std::filesystem::path plots_dir =
      out.plots_dir.empty() ? std::filesystem::path() : prepareDir(out.plots_dir, "--plots");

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
    j["realtime_factor"] = simulated / std::max(wall, 1e-9);
    std::cout << j.dump() << '\n';
    return;
  }
  std::printf("DexTAR crossing, eta = [%g, %g] N*m, plant mismatch %+.0f %%\n", eta[0], eta[1],
              100.0 * config.mismatch);
  std::printf("  crossed:                %s (%d assembly-mode changes)\n", m.crossed ? "yes" : "NO",
              m.assembly_mode_changes);
  std::printf("  max joint error:        %.3f deg (final %.3f deg)\n", m.max_joint_error_deg,
              m.final_joint_error_deg);
  std::printf("  max position error:     %.3f mm\n", m.max_position_error_mm);
  std::printf("  saturated:              %.0f ms, max |tau| %.2f N*m (limit %.0f)\n",
              m.saturated_ms, m.max_abs_torque, config.control.torque_limit);
  std::printf("  min |delta|:            %.4f, crossing speed %.3f m/s\n", m.min_abs_delta,
              m.crossing_speed);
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
};

std::vector<double> parseAnyList(const std::string& text, const char* what) {
  std::size_t count = 1;
  for (char ch : text) count += ch == ',' ? 1U : 0U;
  return parseNumberList(text, count, what);
}

void runMapCommand(const MapOptions& o) {
  const config::DextarConfig config = loadDextar(o.dextar.config);
  const std::vector<double> durations = parseAnyList(o.durations, "--durations");
  const std::vector<double> magnitudes = parseAnyList(o.magnitudes, "--magnitudes");
  for (double d : durations)
    if (!(d >= 0.4 && d <= 20.0))
      throw UsageError("--durations: each must be between 0.4 and 20 s");
  for (double m : magnitudes)
    if (!(m >= 0.0 && m <= config.control.torque_limit))
      throw UsageError("--magnitudes: each must be between 0 and the torque limit");
  const auto& out = o.dextar.output;
  const std::filesystem::path plots_dir =
      out.plots_dir.empty() ? std::filesystem::path() : prepareDir(out.plots_dir, "--plots");
  const std::filesystem::path csv_dir =
      out.csv_dir.empty() ? std::filesystem::path() : prepareDir(out.csv_dir, "--csv");

  ui::CrossingMap map;
  map.magnitudes = magnitudes;
  for (int sign : {1, -1}) {
    for (double duration : durations) {
      ui::CrossingMapRow row;
      row.sign = sign;
      row.duration = duration;
      for (double magnitude : magnitudes) {
        experiment::CrossingSettings settings;
        settings.duration = duration;
        settings.crossing_time = 0.375 * duration;  // the paper's 0.3 s of 0.8 s
        // The paper's η = [−2, 2] is sign +1 at magnitude 2.
        settings.eta = sign * magnitude * five_bar::Joints(-1.0, 1.0);
        const experiment::CrossingRun run =
            experiment::runCrossing(config.model, config.control, config.plant, settings);
        row.crossing_speed = run.summary.crossing_speed;
        row.cells.push_back(run.summary);
      }
      map.rows.push_back(row);
    }
  }
  if (!plots_dir.empty()) {
    OffscreenGui gui;
    try {
      ui::writeCrossingMap(plots_dir / "dextar-crossing-map.png", map);
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string("--plots: ") + e.what());
    }
  }
  json rows = json::array();
  for (const ui::CrossingMapRow& row : map.rows) {
    json cells = json::array();
    for (std::size_t k = 0; k < row.cells.size(); ++k) {
      json cell = summaryJson(row.cells[k]);
      cell["eta"] = toJson(row.sign * magnitudes[k] * five_bar::Joints(-1.0, 1.0));
      cell["magnitude"] = magnitudes[k];
      cells.push_back(cell);
    }
    rows.push_back({{"duration", row.duration},
                    {"crossing_speed", row.crossing_speed},
                    {"sign", row.sign},
                    {"cells", cells}});
  }
  const json result{{"rows", rows}, {"eta_direction", {-1.0, 1.0}}, {"mismatch", config.mismatch}};
  if (!csv_dir.empty()) {
    std::ofstream file(csv_dir / "dextar-crossing-map.csv");
    file << "sign,duration,crossing_speed,magnitude,crossed,max_joint_error_deg,saturated_ms\n";
    for (const ui::CrossingMapRow& row : map.rows)
      for (std::size_t k = 0; k < row.cells.size(); ++k)
        file << row.sign << ',' << row.duration << ',' << row.crossing_speed << ',' << magnitudes[k]
             << ',' << (row.cells[k].crossed ? 1 : 0) << ',' << row.cells[k].max_joint_error_deg
             << ',' << row.cells[k].saturated_ms << '\n';
    if (!file.flush()) throw UsageError("--csv: cannot write the map CSV");
  }
  if (out.json) {
    std::cout << result.dump() << '\n';
    return;
  }
  for (int sign : {1, -1}) {
    std::printf("eta = %s m * [-1, 1] N*m: crossed (max joint error, deg)\n", sign > 0 ? "+" : "-");
    std::printf("%8s %8s |", "T (s)", "v (m/s)");
    for (double m : magnitudes) std::printf(" %7.2g", m);
    std::printf("\n");
    for (const ui::CrossingMapRow& row : map.rows) {
      if (row.sign != sign) continue;
      std::printf("%8.2f %8.3f |", row.duration, row.crossing_speed);
      for (const experiment::CrossingSummary& c : row.cells)
        std::printf(" %c%6.1f", c.crossed ? ' ' : 'x', c.max_joint_error_deg);
      std::printf("\n");
    }
  }
  std::printf("x: did not cross and come back\n");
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

  auto map = std::make_shared<MapOptions>();
  CLI::App* m = run.add_subcommand(
      "dextar-crossing-map",
      "Crossing margin: trajectory duration (crossing speed) x overconstraint magnitude and "
      "sign, each cell crossed or not with its max joint error");
  addDextarOptions(*m, map->dextar, "Write the grid to DIR/dextar-crossing-map.csv");
  m->add_option("--durations", map->durations, "Trajectory durations (s), comma-separated")
      ->default_val(map->durations);
  m->add_option("--magnitudes", map->magnitudes,
                "Overconstraint magnitudes m (N*m), eta = +-m * [-1, 1]")
      ->default_val(map->magnitudes);
  m->callback([map] { runMapCommand(*map); });
}

}  // namespace nacelle::sim
