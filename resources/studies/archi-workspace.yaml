# The ARCHI paper's move class over the workspace: from the paper's start (0.95 m, -0.5 m, π/2),
# 400 ms, sine/ramp, to every goal of a 5 cm grid at θ = 0 (the paper's goal is one of them,
# (1.35, -0.65, 0)), each under the three force distributions. Where does min-∞ pay off
# against min-2, and by how much?
#
#   nacelle-sim study resources/studies/archi-workspace.yaml --out archi-workspace
#
# Goals outside the reachable set, or too fast for the drives, are cells with that status.
format: nacelle-study
version: 1
robot: archi
seed: 1
moves:
  start: [0.95, -0.5, 1.5707963267948966]
  grid:
    x: {from: 0.80, to: 1.45, count: 14}
    y: {from: -0.80, to: -0.25, count: 12}
    theta: 0
durations: [0.4]
profiles: [sine-ramp]
strategies: [two-arm, min-2, min-inf]
