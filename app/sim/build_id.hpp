// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Which build of Nacelle this program is: its version and git commit, as
// cmake/write_build_id.cmake found them when it was built.

namespace nacelle::sim {

/// "0.1.0+3f2a9c1b7d04" ("-dirty" with uncommitted changes, "+unknown" outside git).
const char* buildId();

}  // namespace nacelle::sim
