// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/segment_guard.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <mutex>

#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

namespace nacelle::link {
namespace {

/// A process maps a handful of segments at most (the console: one monitor and one client).
constexpr int kGuardSlots = 16;
/// A client retries an access while the file is whole again at most this often for one
/// repair count; past that the page still faults for another reason and zero pages stand in.
constexpr std::uint64_t kClientRetries = 100000;
/// How long a client's access waits for nacelle-rt to make the file whole again.
constexpr int kClientWaitMs = 100;

struct Guard {
  std::atomic<bool> used{false};
  std::atomic<std::uintptr_t> base{0};
  std::atomic<std::size_t> size{0};
  std::atomic<int> fd{-1};
  std::atomic<int> prot{0};
  std::atomic<GuardRole> role{GuardRole::kClient};
  std::atomic<std::uint64_t> repairs{0};
  std::atomic<bool> lost{false};
};

Guard g_guards[kGuardSlots];
struct sigaction g_previous {};
std::once_flag g_installed;

/// Zero pages over the whole view, with its protection: the process keeps running on memory
/// nobody else shares.
void standIn(Guard& g) {
  void* base = reinterpret_cast<void*>(g.base.load(std::memory_order_acquire));
  ::mmap(base, g.size.load(std::memory_order_acquire), g.prot.load(std::memory_order_acquire),
         MAP_FIXED | MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  g.lost.store(true, std::memory_order_release);
}

/// Whether the file behind `g` is at least as long as the mapping.
bool whole(const Guard& g) {
  struct stat info {};
  return ::fstat(g.fd.load(std::memory_order_acquire), &info) == 0 &&
         static_cast<std::size_t>(info.st_size) >= g.size.load(std::memory_order_acquire);
}

void mend(Guard& g) {
  const std::uint64_t repairs = g.repairs.fetch_add(1, std::memory_order_acq_rel) + 1;
  if (g.lost.load(std::memory_order_acquire)) return;  // anonymous already: nothing to fault
  if (g.role.load(std::memory_order_acquire) == GuardRole::kOwner) {
    const auto size = static_cast<off_t>(g.size.load(std::memory_order_acquire));
    if (whole(g) || ::ftruncate(g.fd.load(std::memory_order_acquire), size) == 0) return;
    standIn(g);
    return;
  }
  // A client: nacelle-rt gives the file its size back at its next access to a lost page, or
  // within 20 ms from its housekeeping thread; a client waits that long (nanosleep is
  // async-signal-safe), then, if it is still short (nacelle-rt gone), reads zeros instead.
  for (int waited = 0; waited < kClientWaitMs && !whole(g); ++waited) {
    timespec millisecond{0, 1'000'000};
    ::nanosleep(&millisecond, nullptr);
  }
  if (whole(g) && repairs % kClientRetries != 0) return;
  standIn(g);
}

void onSigbus(int signal, siginfo_t* info, void* context) {
  const int saved_errno = errno;
  const auto address = reinterpret_cast<std::uintptr_t>(info->si_addr);
  for (Guard& g : g_guards) {
    if (!g.used.load(std::memory_order_acquire)) continue;
    const std::uintptr_t base = g.base.load(std::memory_order_acquire);
    if (address < base || address - base >= g.size.load(std::memory_order_acquire)) continue;
    mend(g);
    errno = saved_errno;
    return;  // the faulting access runs again, on whole or stand-in memory
  }
  errno = saved_errno;
  // Not ours: whoever handled SIGBUS before us, or the default (the process ends as it would
  // have without the guard).
  if ((g_previous.sa_flags & SA_SIGINFO) != 0 && g_previous.sa_sigaction != nullptr) {
    g_previous.sa_sigaction(signal, info, context);
    return;
  }
  if (g_previous.sa_handler != SIG_DFL && g_previous.sa_handler != SIG_IGN &&
      g_previous.sa_handler != nullptr) {
    g_previous.sa_handler(signal);
    return;
  }
  struct sigaction fallback {};
  fallback.sa_handler = SIG_DFL;
  sigemptyset(&fallback.sa_mask);
  ::sigaction(SIGBUS, &fallback, nullptr);
  // Returning re-runs the access, which faults again, now fatally.
}

void install() {
  struct sigaction action {};
  action.sa_sigaction = onSigbus;
  action.sa_flags = SA_SIGINFO;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGBUS, &action, &g_previous);
}

}  // namespace

int guardMapping(void* base, std::size_t size, int fd, int prot, GuardRole role) {
  std::call_once(g_installed, install);
  for (int i = 0; i < kGuardSlots; ++i) {
    Guard& g = g_guards[i];
    if (g.base.load(std::memory_order_acquire) != 0) continue;  // being set up or in use
    std::uintptr_t free_base = 0;
    if (!g.base.compare_exchange_strong(free_base, reinterpret_cast<std::uintptr_t>(base),
                                        std::memory_order_acq_rel))
      continue;
    g.size.store(size, std::memory_order_release);
    g.fd.store(fd, std::memory_order_release);
    g.prot.store(prot, std::memory_order_release);
    g.role.store(role, std::memory_order_release);
    g.repairs.store(0, std::memory_order_release);
    g.lost.store(false, std::memory_order_release);
    g.used.store(true, std::memory_order_release);
    return i;
  }
  return -1;
}

void unguardMapping(int handle) {
  if (handle < 0 || handle >= kGuardSlots) return;
  Guard& g = g_guards[handle];
  g.used.store(false, std::memory_order_release);
  g.fd.store(-1, std::memory_order_release);
  g.base.store(0, std::memory_order_release);
}

std::uint64_t guardRepairs(int handle) {
  if (handle < 0 || handle >= kGuardSlots) return 0;
  return g_guards[handle].repairs.load(std::memory_order_acquire);
}

bool guardKeepWhole(int handle) {
  if (handle < 0 || handle >= kGuardSlots) return false;
  Guard& g = g_guards[handle];
  if (!g.used.load(std::memory_order_acquire) || g.lost.load(std::memory_order_acquire) || whole(g))
    return false;
  g.repairs.fetch_add(1, std::memory_order_acq_rel);
  if (::ftruncate(g.fd.load(std::memory_order_acquire),
                  static_cast<off_t>(g.size.load(std::memory_order_acquire))) != 0)
    standIn(g);
  return true;
}

bool guardLost(int handle) {
  if (handle < 0 || handle >= kGuardSlots) return false;
  return g_guards[handle].lost.load(std::memory_order_acquire);
}

}  // namespace nacelle::link
