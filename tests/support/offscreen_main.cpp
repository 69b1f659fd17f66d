// SPDX-License-Identifier: GPL-3.0-or-later
// main() of every console test: offscreen Qt (test discovery runs it without the test
// environment), and a home of its own in a fresh temporary folder, so that a test's saved
// layout or file-dialog history never reaches the operator's ~/.config, nor the next test.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <QApplication>
#include <string>

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  std::string home = (getenv("TMPDIR") != nullptr ? getenv("TMPDIR") : "/tmp");
  home += "/nacelle-test-home-XXXXXX";
  if (mkdtemp(home.data()) == nullptr) return 2;
  setenv("HOME", home.c_str(), 1);
  setenv("XDG_CONFIG_HOME", (home + "/.config").c_str(), 1);
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int failed = RUN_ALL_TESTS();
  // Left behind on purpose only when a test failed: its layout may explain the failure.
  if (failed == 0) (void)std::system(("rm -rf '" + home + "'").c_str());
  return failed;
}
