// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The segment's file can be truncated by any process of its owner's account, and a mapping of
// a truncated file raises SIGBUS at the next access to a page past its new end: nacelle-rt
// would die in the middle of a cycle with the drives on, a client in the middle of a read.
// The guard keeps the memory: a SIGBUS inside a guarded mapping is mended in the handler and
// the access is retried.
// - nacelle-rt (the owner) gives the file its size back (ftruncate); the lost pages come back
//   as zeros and its cycle, which sees the count of such repairs, e-stops and restores the
//   header.
// - A client waits for nacelle-rt to do so (the file's size, once it is whole again, lets the
//   access through) or, if the file stays short, has zero pages mapped over its view: it reads
//   a segment without magic, which it takes for a lost nacelle-rt, and can attach again.
// Registration and the handler use fixed tables and atomics only: the handler allocates
// nothing, takes no lock, and calls only async-signal-safe functions.

#include <cstddef>
#include <cstdint>

namespace nacelle::link {

enum class GuardRole { kOwner, kClient };

/// Guards [base, base + size), mapped MAP_SHARED from `fd` (kept open by the caller while it
/// is guarded) with protection `prot`. Installs the process's SIGBUS handler at first use,
/// chaining to whatever handler was there before for faults outside every guarded mapping.
/// Returns a handle, or -1 if every one of the table's slots is in use (then unguarded).
int guardMapping(void* base, std::size_t size, int fd, int prot, GuardRole role);
/// Before the mapping is unmapped.
void unguardMapping(int handle);

/// Times the handler found the file behind `handle` shorter than its mapping (any thread,
/// RT included: one atomic load).
std::uint64_t guardRepairs(int handle);
/// Owner, outside the RT thread: gives a short file its size back before anyone faults on it
/// (a page nacelle-rt seldom writes, the event ring's, may be the first a client reads).
/// True if it had to.
bool guardKeepWhole(int handle);
/// The file could not be mended and zero pages stand in for it: the mapping no longer
/// reaches the segment.
bool guardLost(int handle);

}  // namespace nacelle::link
