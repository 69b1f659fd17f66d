// SPDX-License-Identifier: GPL-3.0-or-later
#include "config/archi_config.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "config/config_value.hpp"
#include "config/control_loop_keys.hpp"
#include "units/angles.hpp"

namespace nacelle::config {

namespace {

/// simulation.plant: the simulated robot's own value of each parameter identification measures,
/// under the model's keys, each optional; the drives' as lists of four (a real robot's drives
/// differ from each other).
void readPlantValues(const ConfigDocument& doc, double max_force, plant::ArchiPlantValues& v) {
  const std::string plant = "simulation.plant";
  doc.onlyKeys(plant, {"masses", "friction", "drives"});
  doc.onlyKeys(plant + ".masses", {"carriage_mass", "nacelle_mass", "arm_mass", "nacelle_inertia"});
  doc.onlyKeys(plant + ".friction", {"viscous", "coulomb"});
  doc.onlyKeys(plant + ".drives", {"force_gain"});
  const auto one = [&](const std::string& key, const std::string& unit, double low,
                       double high) -> std::optional<double> {
    if (!doc.has(plant + "." + key)) return std::nullopt;
    return doc.number(plant + "." + key, unit, low, high);
  };
  const auto each = [&](const std::string& key, const std::string& unit, double low,
                        double high) -> std::optional<archi::DriveVector> {
    if (!doc.has(plant + "." + key)) return std::nullopt;
    const std::vector<double> values =
        doc.numbers(plant + "." + key, unit, archi::kDriveCount, low, high);
    return archi::DriveVector(values.data());
  };
  // The model's ranges (and its rule that a drive must be able to overcome its friction).
  v.carriage_mass = each("masses.carriage_mass", "kg", 0.01, 500.0);
  v.nacelle_mass = one("masses.nacelle_mass", "kg", 0.01, 500.0);
  v.arm_mass = one("masses.arm_mass", "kg", 0.0, 500.0);
  v.nacelle_inertia = one("masses.nacelle_inertia", "kg*m^2", 1e-6, 100.0);
  v.viscous_friction = each("friction.viscous", "N*s/m", 0.0, 1e4);
  v.coulomb_friction = each("friction.coulomb", "N", 0.0, 0.5 * max_force);
  // An amplifier or motor constant off by more than half is a wiring or setup fault, not a
  // parameter to identify.
  v.force_gain = each("drives.force_gain", "1", 0.5, 1.5);
}

}  // namespace

archi::ArchiModel loadArchiModel(const std::filesystem::path& file) {
  return loadArchiConfig(file).model;
}

// Every value has a physical range (issue 24): generous for any ARCHI-like lab robot, but no
// 9.2e18 m stroke, 7.5e11 N force limit or 1e-9 damping ratio, which start a machine that no
// command can bring back (a fault that reset never clears) or that has no limit at all.
ArchiConfig loadArchiConfig(const std::filesystem::path& file) {
  return readArchiConfig(ConfigDocument(file, "archi"));
}

ArchiConfig readArchiConfig(const ConfigDocument& doc) {
  ArchiConfig config;
  archi::ArchiModel& m = config.model;

  m.arm_length = doc.number("geometry.arm_length", "m", 0.05, 5.0);
  m.nacelle_half_width = doc.number("geometry.nacelle_half_width", "m", 0.005, 1.0);
  if (m.nacelle_half_width >= m.arm_length)
    doc.fail("geometry.nacelle_half_width", "must be shorter than geometry.arm_length");
  m.working_side = doc.signs("geometry.working_side", 1)[0];

  const double stroke = doc.number("drives.stroke", "m", 0.01, 10.0);
  const std::vector<double> stroke_min =
      doc.numbers("drives.stroke_min", "m", archi::kDriveCount, -10.0, 10.0);
  const double max_speed = doc.number("drives.max_speed", "m/s", 0.01, 20.0);
  const double max_force = doc.number("drives.max_force", "N", 1.0, 5e4);
  for (std::size_t i = 0; i < m.drives.size(); ++i)
    m.drives[i] = {stroke_min[i], stroke_min[i] + stroke, max_speed, max_force};

  m.carriage_mass = doc.number("masses.carriage_mass", "kg", 0.01, 500.0);
  m.nacelle_mass = doc.number("masses.nacelle_mass", "kg", 0.01, 500.0);
  m.arm_mass = doc.number("masses.arm_mass", "kg", 0.0, 500.0);
  m.nacelle_inertia = doc.number("masses.nacelle_inertia", "kg*m^2", 1e-6, 100.0);

  // Pair singularity margins: an arm flat on its rail (0) or vertical (90 deg) is singular.
  m.min_arm_angle =
      doc.number("safety.min_arm_angle", "rad", units::radians(1.0), units::radians(89.0));
  m.max_arm_angle =
      doc.number("safety.max_arm_angle", "rad", units::radians(1.0), units::radians(89.0));
  if (!(m.min_arm_angle < m.max_arm_angle))
    doc.fail("safety.min_arm_angle", "must be below safety.max_arm_angle");
  // θ's range: the kinematics repeat every turn, the nacelle's cables and tools do not.
  m.min_theta = doc.number("safety.min_theta", "rad", units::radians(-360.0), 0.0);
  m.max_theta = doc.number("safety.max_theta", "rad", 0.0, units::radians(360.0));
  if (!(m.max_theta - m.min_theta >= units::radians(10.0)))
    doc.fail("safety.min_theta", "the range of theta must span at least 10 deg");

  m.viscous_friction = doc.number("friction.viscous", "N*s/m", 0.0, 1e4);
  m.coulomb_friction = doc.number("friction.coulomb", "N", 0.0, 1e3);
  // A drive that cannot overcome its own friction can never be moved out of where it is.
  if (m.coulomb_friction >= 0.5 * max_force)
    doc.fail("friction.coulomb", "must be below half of drives.max_force");

  control::ArchiControlSettings& c = config.control;
  // As the gain commands accept (rt/machine/machine_settings.hpp, ARCHI): a slower or less
  // damped controller cannot hold the robot on its moves.
  const ControlLoopKeys loop = readControlLoopKeys(doc, 5.0, 60.0);
  c.rate = loop.rate;
  c.natural_frequency = loop.natural_frequency;
  c.damping_ratio = loop.damping_ratio;
  // As a program's strategy step accepts.
  c.strategy_blend = doc.number("control.strategy_blend", "s", 0.0, 2.0);

  plant::ArchiPlantSettings& p = config.plant;
  p.substeps = doc.whole("simulation.substeps", 1, 100);
  p.force_bandwidth = doc.number("simulation.force_bandwidth", "Hz", 1.0, 1e5);
  p.position_resolution = doc.number("simulation.position_resolution", "m", 0.0, 1e-4);
  p.position_noise = doc.number("simulation.position_noise", "m", 0.0, 1e-4);
  // The supervisor reads speeds from these positions: one count, or the noise's peaks (6
  // sigma, of a difference), in one period must read well below the drives' speed limit, or
  // the machine trips at every enable (1 mm of noise read 2.8 m/s at rest).
  if ((p.position_resolution + 6.0 * std::sqrt(2.0) * p.position_noise) * c.rate > 0.5 * max_speed)
    doc.fail(
        p.position_noise > 0.0 ? "simulation.position_noise" : "simulation.position_resolution",
        "the speed it reads in one control period is above half of drives.max_speed");
  p.mismatch = doc.number("simulation.mismatch", "1", -0.49, 0.49);
  // Sensor offsets of a few millimetres at most: the supervisor's stroke margin is 2 mm, and a
  // larger offset reads a carriage beyond its stroke end from the first cycle.
  const std::vector<double> offsets = doc.numbers("simulation.drive_offsets", "m", 4, -5e-3, 5e-3);
  for (int i = 0; i < 4; ++i) p.drive_offsets[i] = offsets[static_cast<std::size_t>(i)];
  p.end_stop_stiffness = doc.number("simulation.end_stop_stiffness", "N/m", 1e3, 1e8);
  p.end_stop_damping = doc.number("simulation.end_stop_damping", "N*s/m", 0.0, 1e6);
  readPlantValues(doc, max_force, p.values);
  // The end stop on the lightest carriage must be resolved by the simulation's step (RK4 is
  // stable to omega * dt = 2.8; 1 keeps it accurate), or a carriage that touches it flies off.
  // The plant's own carriages: those the end stops act on.
  const plant::ArchiPlantTruth truth = plant::plantTruth(m, p);
  const double lightest = truth.carriage_mass.minCoeff();
  const double dt = 1.0 / (c.rate * p.substeps);
  if (std::sqrt(p.end_stop_stiffness / lightest) * dt > 1.0)
    doc.fail("simulation.end_stop_stiffness",
             "too stiff for the simulation step: raise simulation.substeps or lower it");
  if ((p.end_stop_damping + truth.viscous_friction.maxCoeff()) / lightest * dt > 1.0)
    doc.fail("simulation.end_stop_damping",
             "too strong for the simulation step (with friction.viscous): raise "
             "simulation.substeps or lower it");
  config.hardware = readDriveSetup(doc, archi::kDriveCount, "m", "N", false);
  // Where an unhomed robot is taken to rest: the paper's start unless the config says.
  config.hardware.reference_pose =
      readReferencePose(doc, "m, m, rad", 3, {0.95, -0.5, 1.5707963267948966});
  doc.checkOverridesUsed();
  return config;
}

}  // namespace nacelle::config
