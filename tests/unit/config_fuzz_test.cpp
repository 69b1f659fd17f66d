// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 24, "keep it found": seeded mutation corpora of both robot configurations and of the
// shipped programs, run against the loaders. Each mutant loads, with every value in its
// physical range, or is refused with a ConfigError that names the file, the line and a key (or
// the syntax error); never another exception, never yaml-cpp's own words.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "config/archi_config.hpp"
#include "config/config_error.hpp"
#include "config/dextar_config.hpp"
#include "config/program_file.hpp"
#include "config/resource_paths.hpp"
#include "config/yaml_reader.hpp"
#include "support/fuzz_corpus.hpp"

namespace nacelle::config {
namespace {

using nacelle::testing::Mutant;
using nacelle::testing::mutants;
using nacelle::testing::readWholeFile;

// About 1 s per seed on one core: the CI budget for this in-process part is 10 s.
constexpr std::size_t kMutantsPerSeed = 1500;

/// Why `message` (a refusal of `mutant`, loaded as `file`) does not name its place; "" if it does.
std::string unnamed(const std::string& message, const std::string& file, const Mutant& mutant,
                    const std::set<std::string>& known_keys) {
  if (message.find("yaml-cpp") != std::string::npos ||
      message.find("bad conversion") != std::string::npos)
    return "yaml-cpp's own words";
  if (printable(message) != message) return "not printable UTF-8";
  if (message.size() > 600) return "too long to read";
  if (message.rfind(file + ":", 0) != 0) return "does not start with the file";
  std::size_t i = file.size() + 1;
  const std::size_t digits = i;
  while (i < message.size() && std::isdigit(static_cast<unsigned char>(message[i]))) ++i;
  if (i == digits || message.compare(i, 2, ": ") != 0) return "no line";
  const long line = std::stol(message.substr(digits, i - digits));
  const long lines = static_cast<long>(std::count(mutant.text.begin(), mutant.text.end(), '\n'));
  if (line < 1 || line > lines + 1) return "line " + std::to_string(line) + " is not in the file";
  const std::string rest = message.substr(i + 2);
  // Refusals of the whole file, which has no key to name.
  for (const char* whole : {"not valid YAML", "more than one YAML document",
                            "expected a mapping at the top level", "not a nacelle-program",
                            "a key is empty", "a key must be a word", "aliases", "unknown key"})
    if (rest.rfind(whole, 0) == 0) return "";
  // Otherwise a key: one the loader reads, or one of the file's own (a duplicate, an alias).
  const std::size_t colon = rest.find(": ");
  if (colon == std::string::npos || colon == 0) return "no key";
  const std::string path = rest.substr(0, colon);
  const std::string first = path.substr(0, path.find_first_of(".[ "));
  if (known_keys.count(first) == 0 && printable(mutant.text).find(first) == std::string::npos)
    return "key '" + first + "' is neither the loader's nor the file's";
  return "";
}

std::string tempFile(const std::string& name) {
  return ::testing::TempDir() + "nacelle-fuzz-" + std::to_string(::getpid()) + "-" + name;
}

/// Runs `load` on every mutant of `seed_file`; returns how many loaded.
template <class Load>
std::size_t fuzz(const std::filesystem::path& seed_file, std::uint64_t seed,
                 const std::set<std::string>& known_keys, Load load) {
  const std::string file = tempFile(seed_file.filename().string());
  std::size_t loaded = 0;
  for (const Mutant& m : mutants(readWholeFile(seed_file.string()), seed, kMutantsPerSeed)) {
    {
      // A new file each time: ext4 flushes a truncated one to disk on close (auto_da_alloc),
      // which took three quarters of this test's time.
      std::filesystem::remove(file);
      std::ofstream out(file, std::ios::binary);
      out << m.text;
    }
    try {
      load(file);
      ++loaded;
    } catch (const ConfigError& e) {
      const std::string why = unnamed(e.what(), file, m, known_keys);
      EXPECT_EQ(why, "") << e.what() << "\nafter: " << m.how;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a ConfigError: " << e.what() << "\nafter: " << m.how;
    } catch (...) {
      ADD_FAILURE() << "not even a std::exception, after: " << m.how;
    }
    if (::testing::Test::HasFailure()) break;  // one mutant's story, not a thousand
  }
  std::filesystem::remove(file);
  return loaded;
}

#define EXPECT_IN(value, low, high) \
  EXPECT_TRUE((value) >= (low) && (value) <= (high)) << #value " = " << (value)

const std::set<std::string> kArchiKeys = {"format",  "version",   "robot",  "geometry",
                                          "drives",  "masses",    "safety", "friction",
                                          "control", "simulation"};

TEST(ConfigFuzz, MutatedArchiConfigsLoadInRangeOrAreRefusedByKeyAndLine) {
  const auto begin = std::chrono::steady_clock::now();
  const std::size_t loaded =
      fuzz(defaultRobotConfig("archi"), 0xA4C41, kArchiKeys, [](const std::string& file) {
        const ArchiConfig c = loadArchiConfig(file);
        const archi::ArchiModel& m = c.model;
        // What a loaded configuration must hold whatever the file said (issue 24, item 9).
        EXPECT_IN(m.arm_length, 0.05, 5.0);
        EXPECT_IN(m.nacelle_half_width, 0.005, m.arm_length);
        for (const auto& d : m.drives) {
          EXPECT_IN(d.stroke_min, -10.0, 10.0);
          EXPECT_IN(d.stroke_max - d.stroke_min, 0.01, 10.0);
          EXPECT_IN(d.max_force, 1.0, 5e4);
          EXPECT_IN(d.max_speed, 0.01, 20.0);
        }
        EXPECT_IN(m.carriage_mass, 0.01, 500.0);
        EXPECT_IN(m.nacelle_inertia, 1e-6, 100.0);
        EXPECT_IN(c.control.damping_ratio, 0.5, 2.0);
        EXPECT_IN(c.control.natural_frequency, 5.0, 60.0);
        EXPECT_IN(c.control.rate, 100.0, 10000.0);
        for (const double offset : c.plant.drive_offsets) EXPECT_IN(offset, -5e-3, 5e-3);
        EXPECT_IN(c.plant.end_stop_stiffness, 1e3, 1e8);
        EXPECT_IN(c.plant.position_noise, 0.0, 1e-4);
        EXPECT_IN(c.plant.position_resolution * c.control.rate, 0.0, 0.5 * m.drives[0].max_speed);
      });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  // Some mutants must load, or the corpus tests nothing but the refusals.
  EXPECT_GT(loaded, kMutantsPerSeed / 20) << "of " << kMutantsPerSeed;
  EXPECT_LT(loaded, kMutantsPerSeed / 2) << "of " << kMutantsPerSeed;
  RecordProperty("loaded", static_cast<int>(loaded));
  std::printf("%zu of %zu ARCHI mutants loaded, %.2f s\n", loaded, kMutantsPerSeed, seconds);
}

TEST(ConfigFuzz, MutatedDextarConfigsLoadInRangeOrAreRefusedByKeyAndLine) {
  std::set<std::string> keys = kArchiKeys;
  keys.insert({"model", "loop_stiffness"});
  const std::size_t loaded =
      fuzz(defaultRobotConfig("dextar"), 0xDE7A4, keys, [](const std::string& file) {
        const DextarConfig c = loadDextarConfig(file);
        EXPECT_IN(c.model.base, 0.01, 2.0 * c.model.link_length);
        EXPECT_IN(c.control.torque_limit, 0.01, 1000.0);
        EXPECT_IN(c.control.damping_ratio, 0.5, 2.0);
        EXPECT_IN(c.control.natural_frequency, 2.0, 30.0);
        EXPECT_IN(c.control.epsilon * c.control.alpha, 0.0, 1.0);
        for (const double j : c.control.motor_inertia) EXPECT_IN(j, 1e-5, 10.0);
        EXPECT_IN(c.plant.platform_mass, 0.0005, 150.0);
        EXPECT_IN(c.loop_stiffness, 1e4 / 6.0, 1e12);
        EXPECT_IN(c.plant.substeps, 1, 100);
        EXPECT_IN(c.plant.encoder_resolution * c.control.rate, 0.0, 10.0);
      });
  EXPECT_GT(loaded, kMutantsPerSeed / 20) << "of " << kMutantsPerSeed;
  std::printf("%zu of %zu DexTAR mutants loaded\n", loaded, kMutantsPerSeed);
}

TEST(ProgramFuzz, MutatedProgramsLoadCheckedOrAreRefusedByKeyAndLine) {
  const std::set<std::string> keys = {"format", "version", "robot", "steps", "repeat", "step"};
  for (const char* name : {"archi-pick-and-back.yaml", "dextar-cross-and-back.yaml"}) {
    const std::size_t loaded =
        fuzz(resourceDir() / "programs" / name, 0x960, keys, [](const std::string& file) {
          const program::Program p = loadProgram(file);
          EXPECT_FALSE(p.steps.empty());
          EXPECT_IN(p.repeat, 1, kMaxProgramRepeat);
          for (const program::Step& s : p.steps) {
            EXPECT_IN(s.duration, 0.0, 600.0);
            if (s.kind == program::StepKind::kMove) {
              EXPECT_IN(s.duration, 0.001, 600.0);
            }
            EXPECT_TRUE(s.pose.allFinite());
            EXPECT_IN(s.blend, 0.0, 2.0);
          }
        });
    EXPECT_GT(loaded, kMutantsPerSeed / 20) << name;
    std::printf("%zu of %zu mutants of %s loaded\n", loaded, kMutantsPerSeed, name);
  }
}

}  // namespace
}  // namespace nacelle::config
