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
