// SPDX-License-Identifier: GPL-3.0-or-later
#include "config/dextar_config.hpp"

#include <algorithm>
#include <cmath>

#include "config/config_value.hpp"
#include "config/control_loop_keys.hpp"

namespace nacelle::config {
namespace {

five_bar::FiveBarModel readModel(const ConfigDocument& doc) {
  five_bar::FiveBarModel m;
  m.base = doc.number("geometry.base", "m", 0.01, 2.0);
  m.link_length = doc.number("geometry.link_length", "m", 0.01, 2.0);
  if (m.base >= 2.0 * m.link_length)
    doc.fail("geometry.base", "must be shorter than two links, or the legs cannot meet");
  const std::vector<int> mode = doc.signs("geometry.working_mode", 2);
  for (int leg = 0; leg < 2; ++leg) m.working_mode[leg] = mode[static_cast<std::size_t>(leg)];
  return m;
}

/// simulation.plant: the simulated robot's own value of each parameter identification measures,
/// under the model's keys, each optional (else the model's times 1 + mismatch), with the
/// model's ranges; per motor as lists of two.
void readPlantValues(const ConfigDocument& doc, double torque_limit,
                     plant::FiveBarPlantParameters& p) {
  const std::string plant = "simulation.plant";
  doc.onlyKeys(plant, {"motor_inertia", "coulomb", "viscous", "platform_mass"});
  const auto pair = [&](const char* key, const char* unit, double low, double high,
                        double(&out)[2]) {
    if (!doc.has(plant + "." + key)) return;
    const std::vector<double> v = doc.numbers(plant + "." + key, unit, 2, low, high);
    out[0] = v[0];
    out[1] = v[1];
  };
  pair("motor_inertia", "kg*m^2", 1e-5, 10.0, p.motor_inertia);
  // A motor that cannot overcome its own friction never moves: as model.coulomb.
  pair("coulomb", "N*m", 0.0, 0.5 * torque_limit, p.coulomb);
  pair("viscous", "N*m*s/rad", 0.0, 10.0, p.viscous);
  if (doc.has(plant + ".platform_mass"))
    p.platform_mass = doc.number(plant + ".platform_mass", "kg", 0.001, 100.0);
}

}  // namespace

five_bar::FiveBarModel loadFiveBarModel(const std::filesystem::path& file) {
  return readModel(ConfigDocument(file, "dextar"));
}

// Every value has a physical range (issue 24): generous for any DexTAR-like lab five-bar, but
// nothing that starts a machine no command can bring back.
DextarConfig loadDextarConfig(const std::filesystem::path& file) {
  return readDextarConfig(ConfigDocument(file, "dextar"));
}

DextarConfig readDextarConfig(const ConfigDocument& doc) {
  DextarConfig config;
  config.model = readModel(doc);

  control::FiveBarControlSettings& c = config.control;
  const std::vector<double> inertia = doc.numbers("model.motor_inertia", "kg*m^2", 2, 1e-5, 10.0);
  const std::vector<double> coulomb = doc.numbers("model.coulomb", "N*m", 2, 0.0, 100.0);
  c.platform_mass = doc.number("model.platform_mass", "kg", 0.001, 100.0);
  c.torque_limit = doc.number("model.torque_limit", "N*m", 0.01, 1000.0);
  // Optional: the paper's model has no viscous friction (eq. 28), an identified one may.
  if (doc.has("model.viscous")) {
    const std::vector<double> viscous = doc.numbers("model.viscous", "N*m*s/rad", 2, 0.0, 10.0);
    c.viscous[0] = viscous[0];
    c.viscous[1] = viscous[1];
  }
  for (std::size_t i = 0; i < 2; ++i) {
    // A motor that cannot overcome its own friction can never be moved out of where it is.
    if (coulomb[i] >= 0.5 * c.torque_limit)
      doc.fail("model.coulomb", "must be below half of model.torque_limit");
    c.motor_inertia[i] = inertia[i];
    c.coulomb[i] = coulomb[i];
  }

  // As the gain commands accept (rt/machine/machine_settings.hpp, DexTAR).
  const ControlLoopKeys loop = readControlLoopKeys(doc, 2.0, 30.0);
  c.rate = loop.rate;
  c.natural_frequency = loop.natural_frequency;
  c.damping_ratio = loop.damping_ratio;
  c.epsilon = doc.number("control.epsilon", "1", 0.001, 0.5);
  c.alpha = doc.number("control.alpha", "1", 1.0, 100.0);
  if (!(c.alpha > 1.0) || c.alpha * c.epsilon >= 1.0)
    doc.fail("control.alpha", "must be above 1 with alpha * epsilon below 1");
  c.friction_smoothing = doc.number("control.friction_smoothing", "rad/s", 1e-4, 10.0);

  plant::FiveBarPlantParameters& p = config.plant;
  p.substeps = doc.whole("simulation.substeps", 1, 100);
  p.encoder_resolution = doc.number("simulation.encoder_resolution", "rad", 0.0, 0.01);
  // One count in one period must read well below the supervisor's motor speed trip (40 rad/s,
  // rt/machine/machine_settings.hpp), or a moving motor trips it.
  if (p.encoder_resolution * c.rate > 10.0)
    doc.fail("simulation.encoder_resolution",
             "one count per control period reads above 10 rad/s: a finer encoder, or a slower "
             "control.rate");
  config.mismatch = doc.number("simulation.mismatch", "1", -0.49, 0.49);
  p.coulomb_smoothing = doc.number("simulation.coulomb_smoothing", "rad/s", 1e-4, 10.0);
  const double scale = 1.0 + config.mismatch;
  for (int i = 0; i < 2; ++i) {
    p.motor_inertia[i] = scale * c.motor_inertia[i];
    p.coulomb[i] = scale * c.coulomb[i];
    p.viscous[i] = scale * c.viscous[i];
  }
  p.platform_mass = scale * c.platform_mass;
  p.torque_limit = c.torque_limit;
  readPlantValues(doc, c.torque_limit, p);

  double compliance = 0.0;
  for (const char* term : kLoopStiffnessTerms) {
    const std::string key = std::string("loop_stiffness.") + term;
    // Below 1e4 N/m a 24 N preload would bend a chain by millimetres: not a robot's part.
    compliance += 1.0 / doc.number(key, "N/m", 1e4, 1e12);
  }
  config.loop_stiffness = 1.0 / compliance;
  config.budget_loop_stiffness = config.loop_stiffness;
  config.compliant_loop = doc.whole("simulation.compliant_loop", 0, 1) == 1;
  p.loop_damping_ratio = doc.number("simulation.loop_damping_ratio", "1", 0.0, 1.0);
  p.loop_stiffness = config.compliant_loop ? config.loop_stiffness : 0.0;
  if (config.compliant_loop) {
    // The plant resolves the chains' axial mode with as many RK4 sub-steps as it needs
    // (core/plant/five_bar_plant.cpp, omega * h <= 0.3); a budget that needs more than 100 per
    // control period cannot run in real time.
    const double l = config.model.link_length;
    const double omega =
        std::sqrt(p.loop_stiffness * (2.0 / p.platform_mass +
                                      l * l / std::min(p.motor_inertia[0], p.motor_inertia[1])));
    if (omega / c.rate / 0.3 > 100.0)
      doc.fail("loop_stiffness.distal_link_axial",
               "the chains' stiffness (1/sum of loop_stiffness.*) is too high for the mass and "
               "inertias to simulate at control.rate: lower it, or set simulation.compliant_loop "
               "to 0");
  }
  plant::SimulatedHoming& h = config.simulated_homing;
  const auto pair = [&](const char* key, std::array<double, 2>& out) {
    if (!doc.has(key)) return false;
    const std::vector<double> v = doc.numbers(key, "rad", 2, -10.0, 10.0);
    out = {v[0], v[1]};
    return true;
  };
  h.switches = pair("simulation.home_switch_at", h.switch_at);
  h.index = pair("simulation.index_at", h.index_at);
  pair("simulation.encoder_shift", h.encoder_shift);
  config.hardware = readDriveSetup(doc, 2, "rad", "N*m", true);
  // Where an unhomed robot is taken to rest: the crossing's start unless the config says.
  config.hardware.reference_pose = readReferencePose(doc, "m", 2, {0.0, 0.15});
  doc.checkOverridesUsed();
  return config;
}

}  // namespace nacelle::config
