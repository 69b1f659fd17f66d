# An ARCHI cycle: from the paper's start, a pick to the right, a dwell, a turn, back home.
# nacelle-sim check program resources/programs/archi-pick-and-back.yaml
format: nacelle-program
version: 1
robot: archi
steps:
  - move: {pose: [1.2, -0.6, 0.3], duration: 0.8, profile: sine-ramp}
  - dwell: 0.5
  - move: {pose: [1.35, -0.65, 0.0], duration: 0.4, profile: sine-ramp}
  - strategy: {name: min-inf, blend: 0.05}
  - move: {pose: [1.1, -0.55, 0.5], duration: 0.6, profile: quintic}
  - move: {pose: [0.95, -0.5, 1.5708], duration: 0.6, profile: sine-ramp}
repeat: 2
