// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The two ways a nacelle-ctl command asks nacelle-rt before it acts: is its loop running, and
// will it take this command.

#include <string>

#include "link/link_client.hpp"

namespace nacelle::ctl {

/// Sends and reports a rejection on stderr (unless `quiet`); true if accepted.
bool send(link::LinkClient& client, const link::Command& command, bool quiet = false);

/// Throws LinkError unless nacelle-rt's loop ran within the last second.
void requireResponsive(const link::LinkMonitor& rt, const std::string& name);

/// Prints "nacelle-ctl: rejected (REASON): TEXT" on stderr.
void reportRejection(const link::Reply& reply);

}  // namespace nacelle::ctl
