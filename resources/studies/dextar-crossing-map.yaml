# The DexTAR crossing map of `nacelle-sim run dextar-crossing-map` as a study: the paper's
# crossing P0 → Pf → P0 over 8 durations (crossing speeds) × 8 overconstraint magnitudes × both
# signs of η = sign · magnitude · (−1, 1), on the robot configuration's loop, with nacelle-rt's
# coasting mode tracker and the velocity-only one beside it.
#
#   nacelle-sim study resources/studies/dextar-crossing-map.yaml --out dextar-crossing-map
format: nacelle-study
version: 1
robot: dextar
durations: [0.6, 0.7, 0.8, 1.0, 1.2, 1.6, 2.4, 3.2]
eta:
  magnitudes: [0, 0.5, 1, 1.5, 2, 2.5, 3, 4]
  signs: [1, -1]
trackers: [coasting, velocity]
