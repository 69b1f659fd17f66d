# How robust is each strategy when the real robot is not the model? The ARCHI paper's move
# (0.95, -0.5, π/2) → (1.35, -0.65, 0) in 400 ms, sine/ramp, on 200 simulated robots whose
# masses (and inertia) and friction are each drawn within ±10 % of the configuration's plant
# (itself 3 % heavier than the controller's model), every strategy on every draw.
#
#   nacelle-sim study resources/studies/archi-robustness.yaml --out archi-robustness
format: nacelle-study
version: 1
robot: archi
seed: 1
moves:
  start: [0.95, -0.5, 1.5707963267948966]
  grid:
    x: {from: 1.35, to: 1.35, count: 1}
    y: {from: -0.65, to: -0.65, count: 1}
    theta: 0
durations: [0.4]
strategies: [two-arm, min-2, min-inf]
uncertainty:
  samples: 200
  mass: {distribution: uniform, spread: 0.1}
  friction: {distribution: uniform, spread: 0.1}
