// SPDX-License-Identifier: GPL-3.0-or-later
#include "loop/rt_setup.hpp"

#include <cerrno>
#include <cstring>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <unistd.h>

namespace nacelle::loop {

int defaultCpu() {
  const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
  return cpus > 0 ? static_cast<int>(cpus) - 1 : 0;
}

RtSetupReport setupRealtime(int cpu, int priority) {
  RtSetupReport r;
  // Page faults in the loop would cost tens of µs: lock what we have and what we will map.
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.memory_locked = true;
    r.notes.push_back("memory locked");
  } else {
    r.warnings.push_back(std::string("mlockall refused (") + std::strerror(errno) +
                         "): page faults may add latency");
  }
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    const int error = ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);
    if (error == 0) {
      r.pinned = true;
      r.cpu = cpu;
      r.notes.push_back("pinned to CPU " + std::to_string(cpu));
    } else {
      r.warnings.push_back("CPU affinity " + std::to_string(cpu) + " refused (" +
                           std::strerror(error) + ")");
    }
  }
  // A normal thread's sleeps are rounded up by 50 µs of timer slack; ask for none.
  if (::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL) == 0) {
    r.notes.push_back("timer slack 1 ns");
  } else {
    r.warnings.push_back(std::string("timer slack refused (") + std::strerror(errno) + ")");
  }
  if (priority > 0) {
    sched_param param{};
    param.sched_priority = priority;
    const int error = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param);
    if (error == 0) {
      r.fifo = true;
      r.priority = priority;
      r.notes.push_back("SCHED_FIFO priority " + std::to_string(priority));
    } else {
      r.warnings.push_back("SCHED_FIFO priority " + std::to_string(priority) + " refused (" +
                           std::strerror(error) + "): running as a normal thread");
    }
  }
  return r;
}

}  // namespace nacelle::loop
