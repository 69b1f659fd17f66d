// SPDX-License-Identifier: GPL-3.0-or-later
// The headers every console test parses (Qt Widgets and Test, GoogleTest, Eigen), compiled once
// per build for all of them.
#pragma once

#include "support/test_pch.hpp"

#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>
#include <QTimer>
#include <QWidget>
#include <qcustomplot.h>
