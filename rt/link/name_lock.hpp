// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// One nacelle-rt per instance name, whatever happens to the segment's file: the name is held
// by an abstract Unix socket ("@nacelle-NAME") bound for the RT's whole life. The kernel
// releases it when the process ends, however it ends; no file can be removed, re-moded or
// truncated to free it. (The segment's file alone was not enough: removed while an RT ran, it
// let a second RT start under the same name, and the first one's exit removed the second's.)

#include <cstdint>
#include <string>

namespace nacelle::link {

class NameLock {
 public:
  /// Takes the name; throws LinkError naming the holder's pid if another process has it.
  explicit NameLock(const std::string& name);
  ~NameLock();
  NameLock(const NameLock&) = delete;
  NameLock& operator=(const NameLock&) = delete;

  /// Non-RT thread: closes the connections of processes that asked who holds the name, so
  /// that the next one can ask too. Never blocks.
  void dismissCallers();

  /// The pid holding `name`'s lock, 0 if none (or it cannot be told).
  static std::int32_t holder(const std::string& name);

 private:
  int socket_ = -1;
};

}  // namespace nacelle::link
