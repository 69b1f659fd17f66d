// SPDX-License-Identifier: GPL-3.0-or-later
// main() of every console test: offscreen Qt (test discovery runs it without the test
// environment), and a home of its own in a fresh temporary folder, so that a test's saved
// layout or file-dialog history never reaches the operator's ~/.config, nor the next test.
// Built with NACELLE_OPERATOR_SCREENS, the offscreen desktop has the two screens operators run
// the console on instead of Qt's one 800 × 800: a 1366 × 768 laptop (the primary) and a
// 1920 × 1080 monitor at 150 % (1280 × 720 of Qt's pixels, as X11 at 144 dpi gives it).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <QApplication>
#include <fstream>
#include <string>

namespace {

#ifdef NACELLE_OPERATOR_SCREENS
// The offscreen platform's own configuration: the last screen listed is the primary one.
constexpr const char* kOperatorScreens = R"({"screens": [
  {"name": "1920x1080 at 150%", "x": 2000, "y": 0, "width": 1920, "height": 1080,
   "logicalDpi": 144, "logicalBaseDpi": 96},
  {"name": "1366x768", "x": 0, "y": 0, "width": 1366, "height": 768,
   "logicalDpi": 96, "logicalBaseDpi": 96}
]})";
#endif

std::string offscreenPlatform([[maybe_unused]] const std::string& home) {
#ifdef NACELLE_OPERATOR_SCREENS
  const std::string file = home + "/operator-screens.json";
  std::ofstream(file) << kOperatorScreens;
  return "offscreen:configfile=" + file;
#else
  return "offscreen";
#endif
}

}  // namespace

int main(int argc, char** argv) {
  std::string home = (getenv("TMPDIR") != nullptr ? getenv("TMPDIR") : "/tmp");
  home += "/nacelle-test-home-XXXXXX";
  if (mkdtemp(home.data()) == nullptr) return 2;
  setenv("QT_QPA_PLATFORM", offscreenPlatform(home).c_str(), 1);
  setenv("HOME", home.c_str(), 1);
  setenv("XDG_CONFIG_HOME", (home + "/.config").c_str(), 1);
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int failed = RUN_ALL_TESTS();
  // Left behind on purpose only when a test failed: its layout may explain the failure.
  if (failed == 0) (void)std::system(("rm -rf '" + home + "'").c_str());
  return failed;
}
