#include "config/archi_config.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "config/config_value.hpp"

namespace nacelle::config {
namespace {

void requirePositive(const ConfigDocument& doc, const std::string& key, double value) {
  if (!(value > 0.0)) {
    std::ostringstream problem;
    problem << "must be positive, got " << value;
    doc.fail(key, problem.str());
  }
}

void requireAtLeast(const ConfigDocument& doc, const std::string& key, double value, double low) {
  if (!(value >= low)) {
    std::ostringstream problem;
    problem << "must be at least " << low << ", got " << value;
    doc.fail(key, problem.str());
  }
}

}  // namespace

archi::ArchiModel loadArchiModel(const std::filesystem::path& file) {
  return loadArchiConfig(file).model;
}

ArchiConfig loadArchiConfig(const std::filesystem::path& file) {
  const ConfigDocument doc(file, "archi");
  ArchiConfig config;
  archi::ArchiModel& m = config.model;

  m.arm_length = doc.number("geometry.arm_length", "m");
  requirePositive(doc, "geometry.arm_length", m.arm_length);
  m.nacelle_half_width = doc.number("geometry.nacelle_half_width", "m");
  requirePositive(doc, "geometry.nacelle_half_width", m.nacelle_half_width);
  if (m.nacelle_half_width >= m.arm_length)
    doc.fail("geometry.nacelle_half_width", "must be shorter than geometry.arm_length");
  const double side = doc.number("geometry.working_side", "1");
  if (side != 1.0 && side != -1.0) doc.fail("geometry.working_side", "must be -1 or 1");
  m.working_side = side > 0 ? 1 : -1;

  const double stroke = doc.number("drives.stroke", "m");
  requirePositive(doc, "drives.stroke", stroke);
  const std::vector<double> stroke_min = doc.numbers("drives.stroke_min", "m", archi::kDriveCount);
  const double max_speed = doc.number("drives.max_speed", "m/s");
  requirePositive(doc, "drives.max_speed", max_speed);
  const double max_force = doc.number("drives.max_force", "N");
  requirePositive(doc, "drives.max_force", max_force);
  for (std::size_t i = 0; i < m.drives.size(); ++i)
    m.drives[i] = {stroke_min[i], stroke_min[i] + stroke, max_speed, max_force};

  m.carriage_mass = doc.number("masses.carriage_mass", "kg");
  requirePositive(doc, "masses.carriage_mass", m.carriage_mass);
  m.nacelle_mass = doc.number("masses.nacelle_mass", "kg");
  requirePositive(doc, "masses.nacelle_mass", m.nacelle_mass);
  m.arm_mass = doc.number("masses.arm_mass", "kg");
  if (m.arm_mass < 0.0) doc.fail("masses.arm_mass", "must not be negative");
  m.nacelle_inertia = doc.number("masses.nacelle_inertia", "kg*m^2");
  requirePositive(doc, "masses.nacelle_inertia", m.nacelle_inertia);

  m.min_arm_angle = doc.number("safety.min_arm_angle", "rad");
  m.max_arm_angle = doc.number("safety.max_arm_angle", "rad");
  if (!(m.min_arm_angle > 0.0 && m.min_arm_angle < m.max_arm_angle &&
        m.max_arm_angle < std::numbers::pi / 2))
    doc.fail("safety.min_arm_angle",
             "need 0 < min_arm_angle < max_arm_angle < 90 deg (safety.max_arm_angle)");

  m.viscous_friction = doc.number("friction.viscous", "N*s/m");
  m.coulomb_friction = doc.number("friction.coulomb", "N");
  requireAtLeast(doc, "friction.viscous", m.viscous_friction, 0.0);
  requireAtLeast(doc, "friction.coulomb", m.coulomb_friction, 0.0);

  control::ArchiControlSettings& c = config.control;
  c.natural_frequency = doc.number("control.natural_frequency", "Hz");
  requirePositive(doc, "control.natural_frequency", c.natural_frequency);
  c.damping_ratio = doc.number("control.damping_ratio", "1");
  requirePositive(doc, "control.damping_ratio", c.damping_ratio);
  c.rate = doc.number("control.rate", "Hz");
  // As nacelle-rt's --rate: a faster loop would only busy the CPU, a slower one not control.
  if (!(c.rate >= 100.0 && c.rate <= 10000.0))
    doc.fail("control.rate", "expected 100 to 10000 Hz, got " + std::to_string(c.rate));
  if (c.natural_frequency * 10.0 > c.rate)
    doc.fail("control.natural_frequency", "must be below a tenth of control.rate");
  c.strategy_blend = doc.number("control.strategy_blend", "s");
  requireAtLeast(doc, "control.strategy_blend", c.strategy_blend, 0.0);

  plant::ArchiPlantSettings& p = config.plant;
  const double substeps = doc.number("simulation.substeps", "1");
  if (substeps < 1 || substeps > 100 || substeps != std::floor(substeps))
    doc.fail("simulation.substeps", "must be a whole number from 1 to 100");
  p.substeps = static_cast<int>(substeps);
  p.force_bandwidth = doc.number("simulation.force_bandwidth", "Hz");
  requirePositive(doc, "simulation.force_bandwidth", p.force_bandwidth);
  p.position_resolution = doc.number("simulation.position_resolution", "m");
  requireAtLeast(doc, "simulation.position_resolution", p.position_resolution, 0.0);
  p.position_noise = doc.number("simulation.position_noise", "m");
  requireAtLeast(doc, "simulation.position_noise", p.position_noise, 0.0);
  p.mismatch = doc.number("simulation.mismatch", "1");
  if (!(p.mismatch > -0.5 && p.mismatch < 0.5))
    doc.fail("simulation.mismatch", "must be a fraction between -0.5 and 0.5");
  const std::vector<double> offsets = doc.numbers("simulation.drive_offsets", "m", 4);
  for (int i = 0; i < 4; ++i) p.drive_offsets[i] = offsets[static_cast<std::size_t>(i)];
  p.end_stop_stiffness = doc.number("simulation.end_stop_stiffness", "N/m");
  requirePositive(doc, "simulation.end_stop_stiffness", p.end_stop_stiffness);
  p.end_stop_damping = doc.number("simulation.end_stop_damping", "N*s/m");
  requireAtLeast(doc, "simulation.end_stop_damping", p.end_stop_damping, 0.0);
  return config;
}

}  // namespace nacelle::config
