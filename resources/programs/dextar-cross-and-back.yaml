# A DexTAR cycle: to the crossing's start, the crossing (mode +1 → −1 → +1), a move aside.
format: nacelle-program
version: 1
robot: dextar
steps:
  - move: {pose: [0.0, 0.15], duration: 0.5, profile: quintic}
  - crossing: {}
  - dwell: 0.3
  - move: {pose: [0.03, 0.16], duration: 0.4, profile: quintic}
  - move: {pose: [0.0, 0.15], duration: 0.4, profile: quintic}
repeat: 1
