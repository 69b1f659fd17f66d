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
  # The nacelle's orientation: jogs stop softly inside it, moves and enabling beyond it are
  # refused (half a turn each way; the kinematics alone would allow any number of turns).
  min_theta: {value: -180, unit: deg, source: assumed}
  max_theta: {value: 180, unit: deg, source: assumed}

friction:
  # Linear direct drives on recirculating-ball guides: small, and identified by the controller
  # up to the mismatch below.
  viscous: {value: 8.0, unit: N*s/m, source: assumed}
  coulomb: {value: 6.0, unit: N,     source: assumed}

control:
  # Cartesian PD with computed-torque feed-forward: error dynamics ë + 2ζω ė + ω² e = 0.
  natural_frequency: {value: 25.0, unit: Hz, source: assumed}
  damping_ratio:     {value: 1.0,  unit: "1", source: assumed}
  rate:              {value: 2000, unit: Hz, source: paper}
  # Switching strategy while moving blends the drive forces over this time.
  strategy_blend:    {value: 0.05, unit: s,  source: assumed}

simulation:
  # The plant the controller drives; the controller never reads these.
  # One RK4 step a cycle (the amplifier lag is solved exactly). Without the 1 µm count, 16× finer
  # moves peak forces < 0.001 %, tracking errors < 0.03 %: 1/100 of the count's (controller test)
  substeps:            {value: 1,      unit: "1", source: assumed}
  force_bandwidth:     {value: 800,    unit: Hz,  source: assumed}   # amplifier force loop
  position_resolution: {value: 1.0e-6, unit: m,   source: assumed}   # encoder count
  position_noise:      {value: 0.0,    unit: m,   source: assumed}   # rms, off by default
  # The true plant differs from the controller's model by this fraction (masses and inertia
  # heavier, friction higher) ...
  mismatch:            {value: 0.03,   unit: "1", source: assumed}
  # The plant's own value of any parameter, each optional (else the model's times the
  # mismatch), the drives' as lists of four, e.g.
  #   plant:
  #     masses:   {carriage_mass: {value: [3.1, 3.3, 3.2, 3.4], unit: kg, source: assumed},
  #                nacelle_mass, arm_mass, nacelle_inertia: one value each}
  #     friction: {viscous: [4 values] N*s/m, coulomb: [4 values] N}
  #     drives:   {force_gain: {value: [1, 0.97, 1.02, 1], unit: "1", source: assumed}}
  # ... and its position sensors read with these offsets (up to 5 mm each).
  drive_offsets:       {value: [20.0e-6, -10.0e-6, 15.0e-6, -5.0e-6], unit: m, source: assumed}
  end_stop_stiffness:  {value: 1.0e6,  unit: N/m, source: assumed}
  end_stop_damping:    {value: 2.0e3,  unit: N*s/m, source: assumed}

hardware:
  # How Nacelle reaches the drives. sim: nacelle-rt simulates them (the plant above). hal: a
  # real robot through LinuxCNC's HAL, started with `nacelle-hal FILE.hal` (nacelle-rt refuses
  # it, saying so). The calibration turns the board's units into Nacelle's; it is the default of
  # the HAL parameters nacelle.drive.N.position-scale, position-offset and command-scale, which a
  # setp in the .hal file overrides. Positions are absolute by default (homing: absolute): an
  # offset set here makes them so.
  # A newly wired robot's first power-up: give `commissioning: {value: 0.1, unit: "1",
  # source: assumed}` and it starts in commissioning mode, each drive's command capped at that
  # share of its limit, jogs at that share of their speed, no moves, until the operator leaves
  # it (`nacelle-ctl commissioning off`).
  # Incremental encoders: `homing: reference-pose` (and `reference_pose: {value: [...],
  # ...}`) starts the machine not homed, slow drive jogs only, until `nacelle-ctl home`.
  backend: sim
  position_scale:  {value: [1, 1, 1, 1], unit: m/unit, source: assumed}   # sign: direction
  position_offset: {value: [0, 0, 0, 0], unit: m,      source: assumed}   # at a reading of 0
  command_scale:   {value: [1, 1, 1, 1], unit: unit/N, source: assumed}   # e.g. V per N
