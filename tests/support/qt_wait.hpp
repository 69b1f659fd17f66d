// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Waiting in the console's tests: the event loop runs while the condition is awaited, as it
// does for a user.

#include <QApplication>
#include <QTest>
#include <chrono>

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

}  // namespace nacelle::ui
