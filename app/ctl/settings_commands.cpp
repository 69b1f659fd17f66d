// SPDX-License-Identifier: GPL-3.0-or-later
#include "ctl/settings_commands.hpp"

#include <memory>

#include "ctl/arguments.hpp"
#include "ctl/link_requests.hpp"
#include "distribution/force_distribution.hpp"
#include "link/link_client.hpp"

namespace nacelle::ctl {
namespace {

struct StrategyOptions {
  std::string name;
  double blend = 0.05;
};

int setStrategy(const GlobalOptions& g, const StrategyOptions& o) {
  link::LinkClient client(g.name);
  const auto s = distribution::parseStrategy(o.name);
  if (!s) throw Usage("strategy: expected two-arm, min-2 or min-inf, got '" + o.name + "'");
  link::Command c{};
  c.type = link::CommandType::kSetStrategy;
  c.strategy = static_cast<std::int32_t>(*s);
  c.blend_time = o.blend;
  return send(client, c) ? 0 : 1;
}

int setPreload(const GlobalOptions& g, const std::string& newtons) {
  link::LinkClient client(g.name);
  link::Command c{};
  c.type = link::CommandType::kSetPreload;
  c.preload = parseNumbers(newtons, 1, "preload")[0];
  return send(client, c) ? 0 : 1;
}

/// DexTAR's two-number settings: η into c.eta, (ε, α) into c.gains.
int setPair(const GlobalOptions& g, link::CommandType type, const std::string& text,
            const char* what, double (link::Command::*field)[2]) {
  link::LinkClient client(g.name);
  const auto v = parseNumbers(text, 2, what);
  link::Command c{};
  c.type = type;
  (c.*field)[0] = v[0];
  (c.*field)[1] = v[1];
  return send(client, c) ? 0 : 1;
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
  commands.push_back({eta, [&global, eta_text] {
                        return setPair(global, link::CommandType::kSetOverconstraint, *eta_text,
                                       "eta", &link::Command::eta);
                      }});

  const auto blend_text = std::make_shared<std::string>();
  CLI::App* blend = app.add_subcommand("blend", "DexTAR: set the multi-model blend: epsilon,alpha");
  blend->add_option("values", *blend_text, "EPSILON,ALPHA")->required();
  commands.push_back({blend, [&global, blend_text] {
                        return setPair(global, link::CommandType::kSetBlend, *blend_text, "blend",
                                       &link::Command::gains);
                      }});
}

}  // namespace nacelle::ctl
