// SPDX-License-Identifier: GPL-3.0-or-later
// Every file Nacelle reads goes through one checked reader: /dev/zero, a FIFO, a folder or a
// file over 1 MiB is refused with a message naming it, never read forever or into memory; a
// value of the wrong shape in a robot config is named with its key and line, not yaml-cpp's
// "bad conversion"; a move of a denormal duration in a program is refused.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "config/archi_config.hpp"
#include "config/config_error.hpp"
#include "config/program_file.hpp"
#include "config/resource_paths.hpp"
#include "config/text_file.hpp"

namespace nacelle::config {
namespace {

std::string refusal(const std::filesystem::path& file) {
  try {
    readTextFile(file, "program file");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TextFile, WhatIsNotARegularFileOfSaneSizeIsRefusedByName) {
  EXPECT_NE(refusal("/dev/zero").find("/dev/zero: not a regular file (a device)"),
            std::string::npos)
      << refusal("/dev/zero");
  const std::string fifo = ::testing::TempDir() + "nacelle-test-fifo-" + std::to_string(getpid());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(refusal(fifo).find("a FIFO"), std::string::npos) << "no writer: it must not block";
  ::unlink(fifo.c_str());
  EXPECT_NE(refusal(::testing::TempDir()).find("a folder"), std::string::npos);
  const std::string big = ::testing::TempDir() + "nacelle-test-big.yaml";
  std::ofstream(big) << std::string(kMaxTextFile + 1, '#');
  EXPECT_NE(refusal(big).find("more than a program file can be"), std::string::npos);
  EXPECT_NE(refusal("/no/such/file.yaml").find("no such file"), std::string::npos);
}

TEST(TextFile, AMapWhereATextBelongsIsNamedWithItsKeyAndLine) {
  std::ifstream in(defaultRobotConfig("archi"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "nacelle_mass:";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  const std::size_t source = text.find("source: assumed", at);
  ASSERT_NE(source, std::string::npos);
  text.replace(source, 15, "source: {a: 1}");
  const std::string file = ::testing::TempDir() + "nacelle-test-mutated.yaml";
  std::ofstream(file) << text;
  try {
    loadArchiConfig(file);
    FAIL() << "accepted a mapping as a source";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(":28: masses.nacelle_mass.source: expected a text, got a mapping"),
              std::string::npos)
        << what;
    EXPECT_EQ(what.find("bad conversion"), std::string::npos) << what;
  }
}

TEST(TextFile, AProgramMoveOfADenormalDurationIsRefused) {
  try {
    parseProgram(
        "format: nacelle-program\nversion: 1\nrobot: archi\nsteps:\n"
        "  - move: {pose: [1.35, -0.65, 0], duration: 5e-324}\n",
        "denormal.yaml");
    FAIL() << "accepted a 5e-324 s move";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "denormal.yaml:5: step 1 (move): duration: expected 0.001 to 600 s, got 5e-324"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace nacelle::config
