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
  coulomb_smoothing:  {value: 0.01, unit: rad/s, source: assumed}
