// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/settings_commands.hpp"

#include <memory>
#include <string>
#include <vector>

#include "ctl/arguments.hpp"
#include "ctl/link_requests.hpp"
#include "distribution/force_distribution.hpp"
#include "link/command_names.hpp"
#include "link/link_client.hpp"

namespace nacelle::ctl {
namespace {

struct StrategyOptions {
  std::string name;
  double blend = 0.05;
};

/// Sends `c` (a kSetSettings) and answers as every command does.
int sendSettings(const GlobalOptions& g, const link::Command& c) {
  link::LinkClient client(g.name);
  return send(client, c) ? 0 : 1;
}

int setStrategy(const GlobalOptions& g, const StrategyOptions& o) {
  const auto s = distribution::parseStrategy(o.name);
  if (!s) throw Usage("strategy: expected two-arm, min-2 or min-inf, got '" + o.name + "'");
  return sendSettings(g, link::settingsCommand({{"strategy", static_cast<double>(*s)}}, o.blend));
}

int setPreload(const GlobalOptions& g, const std::string& newtons) {
  return sendSettings(g,
                      link::settingsCommand({{"preload", parseNumbers(newtons, 1, "preload")[0]}}));
}

/// DexTAR's two-number settings: `first`, `second` from "A,B".
int setPair(const GlobalOptions& g, const std::string& text, const char* what, const char* first,
            const char* second) {
  const auto v = parseNumbers(text, 2, what);
  return sendSettings(g, link::settingsCommand({{first, v[0]}, {second, v[1]}}));
}

/// `nacelle-ctl set NAME=VALUE...`: any robot's settings by their channels' names.
int setByName(const GlobalOptions& g, const std::vector<std::string>& assignments, double blend) {
  if (assignments.empty() || assignments.size() > link::kMaxCommandSettings)
    throw Usage("set: give 1 to " + std::to_string(link::kMaxCommandSettings) +
                " NAME=VALUE (the robot's settings: nacelle-ctl status shows them)");
  link::Command c = link::settingsCommand({}, blend);
  for (const std::string& a : assignments) {
    const std::size_t equals = a.find('=');
    if (equals == std::string::npos || equals == 0)
      throw Usage("set: expected NAME=VALUE, got '" + a + "'");
    const std::string name = a.substr(0, equals);
    if (!link::setName(c.settings[c.setting_count].name, name))
      throw Usage("set: the name '" + name + "' is longer than any setting's");
    c.settings[c.setting_count].value = parseNumbers(a.substr(equals + 1), 1, name.c_str())[0];
    ++c.setting_count;
  }
  return sendSettings(g, c);
}

}  // namespace

void addArchiSettingCommands(CLI::App& app, const GlobalOptions& global, Commands& commands) {
  const auto o = std::make_shared<StrategyOptions>();
  CLI::App* strategy = app.add_subcommand("strategy", "Select the force-distribution strategy");
  strategy->add_option("strategy", o->name, "two-arm, min-2 or min-inf")->required();
  strategy->add_option("--blend", o->blend, "Blend time (s)")->default_val(0.05);
  commands.push_back({strategy, [&global, o] { return setStrategy(global, *o); }});

  const auto newtons = std::make_shared<std::string>();
  CLI::App* preload = app.add_subcommand("preload", "Set the two-arm compression preload (N)");
  preload->add_option("newtons", *newtons, "Preload (N)")->required();
  commands.push_back({preload, [&global, newtons] { return setPreload(global, *newtons); }});
}

void addDextarSettingCommands(CLI::App& app, const GlobalOptions& global, Commands& commands) {
  const auto eta_text = std::make_shared<std::string>();
  CLI::App* eta = app.add_subcommand("eta", "DexTAR: set the overconstraint eta of eq. 12 (N*m)");
  eta->add_option("values", *eta_text, "E1,E2 (0,0 cancels it)")->required();
  commands.push_back(
      {eta, [&global, eta_text] { return setPair(global, *eta_text, "eta", "eta1", "eta2"); }});

  const auto blend_text = std::make_shared<std::string>();
  CLI::App* blend = app.add_subcommand("blend", "DexTAR: set the multi-model blend: epsilon,alpha");
  blend->add_option("values", *blend_text, "EPSILON,ALPHA")->required();
  commands.push_back({blend, [&global, blend_text] {
                        return setPair(global, *blend_text, "blend", "epsilon", "alpha");
                      }});
}

void addSetCommand(CLI::App& app, const GlobalOptions& global, Commands& commands) {
  const auto assignments = std::make_shared<std::vector<std::string>>();
  const auto blend = std::make_shared<double>(0.0);
  CLI::App* set = app.add_subcommand(
      "set", "Set the robot's settings by name, together (NAME=VALUE..., e.g. preload=40)");
  set->add_option("assignments", *assignments, "NAME=VALUE, up to four")->required();
  set->add_option("--blend", *blend, "Blend time (s), where the robot blends a setting in")
      ->default_val(0.0);
  commands.push_back(
      {set, [&global, assignments, blend] { return setByName(global, *assignments, *blend); }});
}

}  // namespace nacelle::ctl
