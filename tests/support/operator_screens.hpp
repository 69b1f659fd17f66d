// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The two screens operators run the console on, as a test's parameter: the offscreen desktop of
// a test built with OPERATOR_SCREENS has both (support/offscreen_main.cpp names them).

#include <gtest/gtest.h>

#include <QGuiApplication>
#include <QScreen>
#include <QString>
#include <ostream>
#include <string>

namespace nacelle::ui::testing {

/// The offscreen screen called `name`, or null in a test built without OPERATOR_SCREENS.
inline QScreen* screenNamed(const QString& name) {
  for (QScreen* s : QGuiApplication::screens())
    if (s->name() == name) return s;
  return nullptr;
}

struct OperatorScreen {
  const char* name;
  double pixel_ratio;
};

inline void PrintTo(const OperatorScreen& screen, std::ostream* out) {
  *out << screen.name;
}

/// What a test over the operators' screens runs on: a 1366 × 768 laptop and a 1920 × 1080
/// monitor at 150 %.
inline auto operatorScreens() {
  return ::testing::Values(OperatorScreen{"1366x768", 1.0},
                           OperatorScreen{"1920x1080 at 150%", 1.5});
}

/// The test name's suffix for a screen.
inline std::string operatorScreenName(const ::testing::TestParamInfo<OperatorScreen>& screen) {
  return screen.param.pixel_ratio == 1.0 ? "At1366x768" : "At1920x1080x150";
}

}  // namespace nacelle::ui::testing
