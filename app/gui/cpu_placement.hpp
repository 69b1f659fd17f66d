// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Keeps the console off the CPU that nacelle-rt's loop is pinned to. On a kernel without
// PREEMPT_RT, a SCHED_FIFO thread still waits for whatever the kernel is doing on its CPU for
// another thread (the console's page faults, its X and shared-memory calls): with the console
// free to run on the loop's CPU, the loop's wake-up p99 was 2-3x that of nacelle-rt alone.

#include <QString>

namespace nacelle::gui {

/// The CPU nacelle-rt pins its loop to when started with `rt_cpu` ("" its default, the last
/// CPU; "-1" none): -1 when there is none to avoid or the machine has one CPU.
int rtCpuToAvoid(const QString& rt_cpu);

/// Moves the calling thread (and the threads and processes it starts from now on) off `cpu`.
/// A line for the event log: what was done, or why not.
QString keepOffCpu(int cpu);

}  // namespace nacelle::gui
