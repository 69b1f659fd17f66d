// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Waiting in the console's tests: the event loop runs while the condition is awaited, as it
// does for a user.

#include <QApplication>
#include <QTest>
#include <chrono>
#include <optional>

#include "connection/rt_connection.hpp"

namespace nacelle::ui {

/// Processes events until `done()` or `timeout`.
template <class Done>
bool waitFor(Done done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    QApplication::processEvents(QEventLoop::AllEvents, 10);
    if (done()) return true;
    QTest::qWait(5);
  }
  return done();
}

/// Processes events until every request `rt` sent has had its reply (and a panel has shown it),
/// or `timeout`: the console never waits for nacelle-rt, a test waits as the operator does.
inline bool replied(const RtConnection& rt,
                    std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
  return waitFor([&] { return rt.pendingReplies() == 0; }, timeout);
}

/// Sends `command` and processes events until its reply: a test's request, answered as a
/// panel's is (a rejected reply if none came within `timeout`).
inline link::Reply ask(RtConnection& rt, const link::Command& command,
                       std::chrono::milliseconds timeout = std::chrono::milliseconds(1000)) {
  std::optional<link::Reply> reply;
  rt.send(
      command, nullptr, [&](const link::Reply& r) { reply = r; },
      static_cast<int>(timeout.count()));
  waitFor([&] { return reply.has_value(); }, timeout + std::chrono::milliseconds(500));
  if (!reply) {
    reply.emplace();
    reply->status = link::ReplyStatus::kRejected;
  }
  return *reply;
}

}  // namespace nacelle::ui
