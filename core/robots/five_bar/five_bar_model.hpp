// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The constant description of a symmetric five-bar (DexTAR): two motors on the base at
// A = (−a/2, 0) and E = (a/2, 0), proximal links A–B and E–D, distal links B–C and D–C, all of
// length l. Filled by the config loader from resources/robots/dextar.yaml.

namespace nacelle::five_bar {

struct FiveBarModel {
  double base = 0.0;         ///< a: distance between the motor axes (m)
  double link_length = 0.0;  ///< l: every link (m)
  /// Working mode: +1 or −1 per leg, the side of its proximal link the elbow B (or D) lies on
  /// as seen from C; it does not change in use.
  int working_mode[2] = {1, -1};
};

}  // namespace nacelle::five_bar
