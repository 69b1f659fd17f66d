# DexTAR: the five-bar of the singularity-crossing paper (shared/seeds/002). Every value is
# {value, unit, source}; source "paper" when the paper (or shared/DESIGN.md from it) gives it.
format: nacelle-robot
version: 1
robot: dextar

geometry:
  base:        {value: 0.118, unit: m, source: paper}   # distance between the motor axes
  link_length: {value: 0.09,  unit: m, source: paper}   # all four links
  # Elbows outward: leg 1's elbow B to the left of the line A→C (+1), leg 2's D to the right
  # of E→C (−1): the mode in which the paper's singular point has q1 ≈ 110°.
  working_mode: {value: [1, -1], unit: "1", source: assumed}

model:
  # The identified dynamic model of paper eq. 28; the controller uses these as they are.
  motor_inertia: {value: [0.0137, 0.0145], unit: kg*m^2, source: paper}   # zz_1R, zz_2R
  coulomb:       {value: [0.30, 0.37],     unit: N*m,    source: paper}   # fs_1, fs_2
  platform_mass: {value: 0.51,             unit: kg,     source: paper}   # m_R
  # Optional: viscous: {value: [fv_1, fv_2], unit: N*m*s/rad, ...}; the paper's model has none.
  torque_limit:  {value: 8.0,              unit: N*m,    source: paper}

control:
  rate:              {value: 1000, unit: Hz, source: paper}
  natural_frequency: {value: 10,   unit: Hz, source: assumed}   # joint error dynamics
  damping_ratio:     {value: 1.0,  unit: "1", source: assumed}
  # Multi-model blend: τ* alone for |δ| < ε, the general model alone from |δ| ≥ α·ε.
  epsilon:           {value: 0.05, unit: "1", source: assumed}
  alpha:             {value: 4.0,  unit: "1", source: assumed}
  friction_smoothing: {value: 0.05, unit: rad/s, source: assumed}

simulation:
  # The plant the controller drives; the controller never reads these. RK4 sub-steps per 1 ms.
  substeps:           {value: 10, unit: "1", source: assumed}
  # 2^18 counts per turn.
  encoder_resolution: {value: 2.3968e-5, unit: rad, source: assumed}
  # The plant's inertias, mass and friction exceed the identified model by this fraction (the
  # paper's model predicts torques within 10 %).
  mismatch:           {value: 0.05, unit: "1", source: assumed}
  # The plant's own value of any parameter, each optional (else the model's times 1 + the
  # mismatch), per motor as lists of two, e.g.
  #   plant:
  #     motor_inertia: {value: [0.0150, 0.0141], unit: kg*m^2, source: assumed}
  #     coulomb:       {value: [0.33, 0.41], unit: N*m, source: assumed}
  #     viscous:       {value: [0.004, 0.006], unit: N*m*s/rad, source: assumed}
  #     platform_mass: {value: 0.55, unit: kg, source: assumed}
  coulomb_smoothing:  {value: 0.01, unit: rad/s, source: assumed}
  # 1: each distal chain is a spring of the stiffness below (the loop is compliant, the
  # controller keeps the nominal lengths); 0: rigid links, the constrained dynamics.
  compliant_loop:     {value: 1, unit: "1", source: assumed}
  # Of the platform's axial mode on the chains: bolted aluminium structures are 1-5 %.
  loop_damping_ratio: {value: 0.02, unit: "1", source: assumed}

# The stiffness budget of one distal chain, along its axis, fixed from the parts before the
# crossing experiment was run with it (issue 14) and kept since. The paper gives no part data,
# so every term is assumed; the reasoning is beside it. At the singular pose the distal link
# makes 70 deg with the proximal one, so a load N along the chain bends the proximal link and
# twists the motor shaft with N sin 70 at B; their compliance along the chain is sin^2(70)/k.
# The series sum, k_eff = 1 / sum(1/k_i), is 9.3e5 N/m: a 24 N preload (eta = 2 N*m) shortens a
# chain by 26 um. nacelle-sim's --stiffness-scale multiplies k_eff to show how much rides on it.
loop_stiffness:
  # EA/L: aluminium 6061 (E = 69 GPa), a 15 x 5 mm bar, L = 90 mm.
  distal_link_axial:     {value: 5.75e7, unit: N/m, source: assumed}
  # Elbow joint B: a pair of small preloaded ball bearings (catalogue radial stiffness about
  # 15 N/um each) on their pin, less for the pin's bending.
  elbow_joint:           {value: 2.0e7,  unit: N/m, source: assumed}
  # Platform joint C: the same pair.
  platform_joint:        {value: 2.0e7,  unit: N/m, source: assumed}
  # Proximal link in-plane bending, a 90 mm cantilever 20 mm wide and 8 mm thick:
  # 3EI/L^3 = 1.51e6 N/m at B, / sin^2(70) along the chain.
  proximal_link_bending: {value: 1.71e6, unit: N/m, source: assumed}
  # Motor shaft and hub between encoder and link: 2e4 N*m/rad, / (l sin 70)^2 along the chain.
  motor_shaft_torsion:   {value: 2.8e6,  unit: N/m, source: assumed}
  # Motor bearings and the frame that holds the motor.
  motor_support:         {value: 5.0e7,  unit: N/m, source: assumed}

hardware:
  # How Nacelle reaches the motors: sim (nacelle-rt simulates them) or hal (a real robot through
  # LinuxCNC's HAL, `nacelle-hal FILE.hal`). The calibration is the default of the HAL
  # parameters nacelle.motor.N.position-scale, position-offset and command-scale. Angles are
  # absolute by default (homing: absolute): an offset set here makes them so.
  # A newly wired robot's first power-up: give `commissioning: {value: 0.1, unit: "1",
  # source: assumed}` and it starts in commissioning mode, each drive's command capped at that
  # share of its limit, jogs at that share of their speed, no moves, until the operator leaves
  # it (`nacelle-ctl commissioning off`).
  # Incremental encoders: `homing: reference-pose` (and `reference_pose: {value: [...],
  # ...}`) starts the machine not homed, slow drive jogs only, until `nacelle-ctl home`.
  backend: sim
  position_scale:  {value: [1, 1], unit: rad/unit,   source: assumed}
  position_offset: {value: [0, 0], unit: rad,        source: assumed}
  command_scale:   {value: [1, 1], unit: unit/N*m,   source: assumed}
