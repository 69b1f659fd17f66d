// SPDX-License-Identifier: GPL-3.0-or-later
// The headers nearly every test parses, compiled once per build (CI's time goes into the
// ~50 test executables' builds, and a third of each test's compile was these headers).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
