// SPDX-License-Identifier: GPL-3.0-or-later
#include "cpu_placement.hpp"

#include <cerrno>
#include <cstring>

#include <sched.h>
#include <unistd.h>

namespace nacelle::gui {

int rtCpuToAvoid(const QString& rt_cpu) {
  const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
  if (cpus < 2) return -1;
  if (rt_cpu.isEmpty()) return static_cast<int>(cpus) - 1;  // nacelle-rt's default
  bool ok = false;
  const int cpu = rt_cpu.toInt(&ok);
  return ok && cpu >= 0 && cpu < cpus ? cpu : -1;
}

QString keepOffCpu(int cpu) {
  if (cpu < 0) return {};
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) != 0)
    return QString("console CPU placement unknown (%1)").arg(std::strerror(errno));
  if (!CPU_ISSET(cpu, &set)) return QString("console already off CPU %1").arg(cpu);
  CPU_CLR(cpu, &set);
  if (CPU_COUNT(&set) == 0) return QString("console left on CPU %1: it has no other").arg(cpu);
  if (::sched_setaffinity(0, sizeof set, &set) != 0)
    return QString("console left on CPU %1 (%2)").arg(cpu).arg(std::strerror(errno));
  return QString("console kept off CPU %1, nacelle-rt's").arg(cpu);
}

}  // namespace nacelle::gui
