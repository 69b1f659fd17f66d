# What decides the peak drive force of the ARCHI paper's move: the controller's gains or the
# real robot's masses? The paper's move (0.95, -0.5, π/2) → (1.35, -0.65, 0) in 400 ms,
# sine/ramp, under the three force distributions, at 128 points of a Latin hypercube over the
# controller's natural frequency and damping ratio (log-spaced) and the simulated robot's own
# carriage masses (all four alike) and nacelle mass. The controller keeps the configuration's
# nominal model throughout: the masses are the plant's truth, which it does not know.
#
#   nacelle-sim study resources/studies/archi-gains-and-masses.yaml --dry-run
#   nacelle-sim study resources/studies/archi-gains-and-masses.yaml --out gains-and-masses
#   nacelle-sim study plot gains-and-masses        # gains-and-masses/sweep.png and .svg
format: nacelle-study
version: 1
robot: archi
seed: 1
moves:
  pairs: [[[0.95, -0.5, 1.5707963267948966], [1.35, -0.65, 0]]]
durations: [0.4]
strategies: [two-arm, min-2, min-inf]
sweep:
  design: latin-hypercube
  points: 128
  seed: 7
  parameters:
    control.natural_frequency: {from: 10, to: 40, unit: Hz}
    control.damping_ratio: {from: 0.5, to: 2, spacing: log, unit: "1"}
    simulation.plant.masses.carriage_mass: {from: 2.8, to: 3.6, unit: kg}
    simulation.plant.masses.nacelle_mass: {from: 0.8, to: 2.0, unit: kg}
