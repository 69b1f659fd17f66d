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

}  // namespace

archi::ArchiModel loadArchiModel(const std::filesystem::path& file) {
  const ConfigDocument doc(file, "archi");
  archi::ArchiModel m;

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
  return m;
}

}  // namespace nacelle::config
