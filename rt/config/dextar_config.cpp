#include "config/dextar_config.hpp"

#include <cmath>

#include "config/config_value.hpp"

namespace nacelle::config {
namespace {

five_bar::FiveBarModel readModel(const ConfigDocument& doc) {
  five_bar::FiveBarModel m;
  m.base = doc.number("geometry.base", "m");
  m.link_length = doc.number("geometry.link_length", "m");
  if (!(m.base > 0.0)) doc.fail("geometry.base", "must be positive");
  if (!(m.link_length > 0.0)) doc.fail("geometry.link_length", "must be positive");
  if (m.base >= 2.0 * m.link_length)
    doc.fail("geometry.base", "must be shorter than two links, or the legs cannot meet");
  const std::vector<double> mode = doc.numbers("geometry.working_mode", "1", 2);
  for (int leg = 0; leg < 2; ++leg) {
    if (mode[static_cast<std::size_t>(leg)] != 1.0 && mode[static_cast<std::size_t>(leg)] != -1.0)
      doc.fail("geometry.working_mode", "each leg's mode must be -1 or 1");
    m.working_mode[leg] = mode[static_cast<std::size_t>(leg)] > 0 ? 1 : -1;
  }
  return m;
}

void requirePositive(const ConfigDocument& doc, const char* key, double v) {
  if (!(v > 0.0)) doc.fail(key, "must be positive");
}

void requireAtLeast(const ConfigDocument& doc, const char* key, double v, double low) {
  if (!(v >= low)) doc.fail(key, "must not be negative");
}

}  // namespace

five_bar::FiveBarModel loadFiveBarModel(const std::filesystem::path& file) {
  return readModel(ConfigDocument(file, "dextar"));
}

DextarConfig loadDextarConfig(const std::filesystem::path& file) {
  const ConfigDocument doc(file, "dextar");
  DextarConfig config;
  config.model = readModel(doc);

  control::FiveBarControlSettings& c = config.control;
  const std::vector<double> inertia = doc.numbers("model.motor_inertia", "kg*m^2", 2);
  const std::vector<double> coulomb = doc.numbers("model.coulomb", "N*m", 2);
  for (std::size_t i = 0; i < 2; ++i) {
    if (!(inertia[i] > 0.0)) doc.fail("model.motor_inertia", "each inertia must be positive");
    if (!(coulomb[i] >= 0.0)) doc.fail("model.coulomb", "friction must not be negative");
    c.motor_inertia[i] = inertia[i];
    c.coulomb[i] = coulomb[i];
  }
  c.platform_mass = doc.number("model.platform_mass", "kg");
  requirePositive(doc, "model.platform_mass", c.platform_mass);
  c.torque_limit = doc.number("model.torque_limit", "N*m");
  requirePositive(doc, "model.torque_limit", c.torque_limit);

  c.rate = doc.number("control.rate", "Hz");
  // As nacelle-rt's --rate: a faster loop would only busy the CPU, a slower one not control.
  if (!(c.rate >= 100.0 && c.rate <= 10000.0))
    doc.fail("control.rate", "expected 100 to 10000 Hz, got " + std::to_string(c.rate));
  c.natural_frequency = doc.number("control.natural_frequency", "Hz");
  requirePositive(doc, "control.natural_frequency", c.natural_frequency);
  if (c.natural_frequency * 10.0 > c.rate)
    doc.fail("control.natural_frequency", "must be below a tenth of control.rate");
  c.damping_ratio = doc.number("control.damping_ratio", "1");
  requirePositive(doc, "control.damping_ratio", c.damping_ratio);
  c.epsilon = doc.number("control.epsilon", "1");
  if (!(c.epsilon > 0.0 && c.epsilon < 1.0)) doc.fail("control.epsilon", "must be in (0, 1)");
  c.alpha = doc.number("control.alpha", "1");
  if (!(c.alpha > 1.0) || c.alpha * c.epsilon >= 1.0)
    doc.fail("control.alpha", "must be above 1 with alpha * epsilon below 1");
  c.friction_smoothing = doc.number("control.friction_smoothing", "rad/s");
  requirePositive(doc, "control.friction_smoothing", c.friction_smoothing);

  plant::FiveBarPlantParameters& p = config.plant;
  const double substeps = doc.number("simulation.substeps", "1");
  if (substeps < 1 || substeps > 100 || substeps != std::floor(substeps))
    doc.fail("simulation.substeps", "must be a whole number from 1 to 100");
  p.substeps = static_cast<int>(substeps);
  p.encoder_resolution = doc.number("simulation.encoder_resolution", "rad");
  requireAtLeast(doc, "simulation.encoder_resolution", p.encoder_resolution, 0.0);
  config.mismatch = doc.number("simulation.mismatch", "1");
  if (!(config.mismatch > -0.5 && config.mismatch < 0.5))
    doc.fail("simulation.mismatch", "must be a fraction between -0.5 and 0.5");
  p.coulomb_smoothing = doc.number("simulation.coulomb_smoothing", "rad/s");
  requirePositive(doc, "simulation.coulomb_smoothing", p.coulomb_smoothing);
  const double scale = 1.0 + config.mismatch;
  for (int i = 0; i < 2; ++i) {
    p.motor_inertia[i] = scale * c.motor_inertia[i];
    p.coulomb[i] = scale * c.coulomb[i];
  }
  p.platform_mass = scale * c.platform_mass;
  p.torque_limit = c.torque_limit;

  double compliance = 0.0;
  for (const char* term : kLoopStiffnessTerms) {
    const std::string key = std::string("loop_stiffness.") + term;
    const double k = doc.number(key, "N/m");
    // Below 1e4 N/m a 24 N preload would bend a chain by millimetres: not a robot's part.
    if (!(k >= 1e4 && k <= 1e12)) doc.fail(key, "expected 1e4 to 1e12 N/m");
    compliance += 1.0 / k;
  }
  config.loop_stiffness = 1.0 / compliance;
  config.budget_loop_stiffness = config.loop_stiffness;
  const double compliant = doc.number("simulation.compliant_loop", "1");
  if (compliant != 0.0 && compliant != 1.0)
    doc.fail("simulation.compliant_loop", "must be 0 (rigid links) or 1 (compliant chains)");
  config.compliant_loop = compliant == 1.0;
  p.loop_damping_ratio = doc.number("simulation.loop_damping_ratio", "1");
  if (!(p.loop_damping_ratio >= 0.0 && p.loop_damping_ratio <= 1.0))
    doc.fail("simulation.loop_damping_ratio", "must be between 0 and 1");
  p.loop_stiffness = config.compliant_loop ? config.loop_stiffness : 0.0;
  return config;
}

}  // namespace nacelle::config
