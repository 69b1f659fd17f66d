// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The two ways a nacelle-ctl command asks nacelle-rt before it acts: is its loop running, and
// will it take this command.

#include <chrono>
#include <string>

#include "link/link_client.hpp"

namespace nacelle::ctl {

/// Sends and reports a rejection on stderr (unless `quiet`); true if accepted.
bool send(link::LinkClient& client, const link::Command& command, bool quiet = false);

/// Throws LinkError unless nacelle-rt's loop ran within the last second.
void requireResponsive(const link::LinkMonitor& rt, const std::string& name);

/// Prints "nacelle-ctl: rejected (REASON): TEXT" on stderr.
void reportRejection(const link::Reply& reply);

/// Heartbeats for `duration`; false if the RT went away or took our slot meanwhile.
bool keepAlive(link::LinkClient& client, std::chrono::milliseconds duration);

/// A quintic move to `pose` (x, y, θ; DexTAR's θ unused) in `duration` s, waited for until it
/// ended; false with the reason in `why` ("refused: …" when nacelle-rt would not take it).
bool moveAndWait(link::LinkClient& client, const double* pose, double duration, std::string& why);

}  // namespace nacelle::ctl
