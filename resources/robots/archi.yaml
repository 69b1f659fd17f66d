# ARCHI: the planar over-actuated parallel sub-mechanism of Marquet, Company, Krut, Gascuel and
# Pierrot, "Control of a 3-DOF Over-Actuated Parallel Mechanism", DETC 2002 (shared/seeds/000).
#
# Every value is {value, unit, source}. source is "paper" when the paper states it, "assumed"
# when it is ours; the comment says why we chose it. Units are checked on load.
format: nacelle-robot
version: 1
robot: archi

geometry:
  arm_length:         {value: 0.88,  unit: m, source: paper}
  # The paper gives a nacelle width of 0.11 m; its J_m uses d from C to each joint point.
  nacelle_half_width: {value: 0.055, unit: m, source: paper}
  # The paper's poses have y < 0: the nacelle hangs below the rails.
  working_side:       {value: -1, unit: "1", source: assumed}

drives:
  stroke:    {value: 0.9, unit: m,   source: paper}
  # Where each 0.9 m stroke starts on the common x axis. Drives 1, 3 (left of each joint point)
  # and 2, 4 (right) share the two ends of the base; placed to contain the paper's move.
  stroke_min: {value: [0.05, 1.25, 0.05, 1.25], unit: m, source: assumed}
  max_speed: {value: 2.5, unit: m/s, source: paper}
  max_force: {value: 750, unit: N,   source: paper}

masses:
  carriage_mass:   {value: 3.15, unit: kg, source: paper}
  # 4 × 3.15 kg carriages + nacelle + 4 arms ≈ the paper's 15 kg of moving masses.
  nacelle_mass:    {value: 1.2,  unit: kg, source: assumed}
  arm_mass:        {value: 0.3,  unit: kg, source: assumed}
  nacelle_inertia: {value: 0.01, unit: kg*m^2, source: assumed}

safety:
  # Pair singularity margins: an arm flat on its rail loses y, a vertical one joins the
  # carriages of its pair.
  min_arm_angle: {value: 10, unit: deg, source: assumed}
  max_arm_angle: {value: 80, unit: deg, source: assumed}
