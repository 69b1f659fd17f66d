// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An offline figure written twice: the PNG a README shows and, beside it with the same name,
// an SVG a paper scales without loss (QCustomPlot draws onto any painter; QSvgGenerator is
// one). Throws std::runtime_error naming the file it could not write.

#include <filesystem>

class QCustomPlot;

namespace nacelle::ui {

/// Writes `plot` at `width` × `height` as `png` and as `png` with the extension .svg.
void writeFigure(QCustomPlot& plot, const std::filesystem::path& png, int width, int height);

}  // namespace nacelle::ui
