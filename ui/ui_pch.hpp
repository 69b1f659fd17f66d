// SPDX-License-Identifier: GPL-3.0-or-later
// The headers every file of the console and its figures parses, compiled once per build.
// qcustomplot.h alone includes all of QtWidgets, QtGui and QtPrintSupport: ten seconds of
// parsing in each file that draws a plot, and the build runs on two cores.
#pragma once

#include <qcustomplot.h>
#include <Eigen/Dense>
#include <QtWidgets>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>
