# A DexTAR cycle: the crossing (mode +1 → −1 → +1, from P0 and back), a dwell, a move aside
# and back to P0.  nacelle-sim check program --robot dextar resources/programs/dextar-cross-and-back.yaml
format: nacelle-program
version: 1
robot: dextar
steps:
  - move: {pose: [0.0, 0.15], duration: 0.5, profile: quintic}
  - crossing: {}
  - dwell: 0.3
  - move: {pose: [0.02, 0.14], duration: 0.4, profile: quintic}
  - move: {pose: [0.0, 0.15], duration: 0.4, profile: quintic}
repeat: 1
