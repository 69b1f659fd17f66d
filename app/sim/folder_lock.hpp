// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// One writer per result folder: a study (or a merge) holds an flock on DIR/.nacelle-sim.lock
// for as long as it writes there, so that a second run into the same folder is refused instead
// of both rewriting cells.csv under each other (rows were lost). The kernel drops the lock with
// its process, however that ends: a killed run never leaves the folder locked.

#include <filesystem>
#include <string>

namespace nacelle::sim {

class FolderLock {
 public:
  /// Takes `dir`'s lock, or throws UsageError naming `what` (e.g. "--out") and the process
  /// that holds it.
  FolderLock(const std::filesystem::path& dir, const std::string& what);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace nacelle::sim
