#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The peak drive force of each strategy in an ARCHI study, from its cells.jsonl, with the
Python standard library only (json, statistics): a line of quantiles per group (duration,
profile, strategy) on stdout, and a figure of them as SVG, one box per group.

    nacelle-sim study resources/studies/archi-robustness.yaml --out rb
    python3 resources/studies/peaks_by_strategy.py rb peaks.svg

Cells that did not run (a refused move) are left out and counted."""

import json
import statistics
import sys
from collections import defaultdict
from xml.sax.saxutils import escape

COLOURS = {"two-arm": "#e69f00", "min-2": "#4fc3f7", "min-inf": "#2e7d32"}
ORDER = ["two-arm", "min-2", "min-inf"]  # the paper's


def read_groups(folder):
    """{(duration, profile, strategy): [peak N, ...]} of the cells that ran, and how many did not."""
    groups, refused = defaultdict(list), 0
    with open(f"{folder}/cells.jsonl", encoding="utf-8") as lines:
        for line in lines:
            cell = json.loads(line)
            if cell["status"] != "ok":
                refused += 1
                continue
            groups[(cell["duration"], cell["profile"], cell["strategy"])].append(cell["peak"])
    return groups, refused


def quantiles(values):
    """min, p25, median, p75, max (the exclusive method; one value is all five)."""
    if len(values) == 1:
        return [values[0]] * 5
    p25, median, p75 = statistics.quantiles(values, n=4)
    return [min(values), p25, median, p75, max(values)]


def svg_figure(rows, width=640, height=360):
    """One box (p25 to p75, a line at the median, whiskers to min and max) per group."""
    left, right, top, bottom = 70, 20, 40, 70
    top_value = 1.1 * max(q[4] for _, q in rows)
    y = lambda v: top + (height - top - bottom) * (1.0 - v / top_value)
    step = (width - left - right) / len(rows)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="sans-serif" font-size="12">',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text x="{width / 2}" y="22" text-anchor="middle" font-size="14">'
           'Peak drive force by strategy (N)</text>']
    for tick in range(0, int(top_value) + 1, max(1, int(top_value / 5) // 10 * 10 or 1)):
        out.append(f'<line x1="{left}" x2="{width - right}" y1="{y(tick):.1f}" '
                   f'y2="{y(tick):.1f}" stroke="#dddddd"/>')
        out.append(f'<text x="{left - 6}" y="{y(tick) + 4:.1f}" text-anchor="end">{tick}</text>')
    for k, ((duration, profile, strategy), (lo, p25, median, p75, hi)) in enumerate(rows):
        x = left + step * (k + 0.5)
        colour = COLOURS.get(strategy, "#888888")
        out.append(f'<line x1="{x:.1f}" x2="{x:.1f}" y1="{y(hi):.1f}" y2="{y(lo):.1f}" '
                   f'stroke="{colour}"/>')
        out.append(f'<rect x="{x - step / 4:.1f}" y="{y(p75):.1f}" width="{step / 2:.1f}" '
                   f'height="{max(1.0, y(p25) - y(p75)):.1f}" fill="{colour}" '
                   f'fill-opacity="0.35" stroke="{colour}"/>')
        out.append(f'<line x1="{x - step / 4:.1f}" x2="{x + step / 4:.1f}" y1="{y(median):.1f}" '
                   f'y2="{y(median):.1f}" stroke="black" stroke-width="2"/>')
        label = escape(f"{strategy}, {duration:g} s {profile}")
        out.append(f'<text x="{x:.1f}" y="{height - bottom + 18}" text-anchor="middle">'
                   f'{label}</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main(argv):
    if len(argv) != 3:
        print("usage: peaks_by_strategy.py RESULT_DIR FIGURE.svg", file=sys.stderr)
        return 2
    try:
        groups, refused = read_groups(argv[1])
    except (OSError, ValueError, KeyError) as e:
        print(f"peaks_by_strategy.py: {argv[1]}: not an ARCHI study's result folder ({e})",
              file=sys.stderr)
        return 2
    if not groups:
        print(f"peaks_by_strategy.py: {argv[1]}: no cell ran", file=sys.stderr)
        return 1
    order = lambda key: (key[0], key[1], ORDER.index(key[2]) if key[2] in ORDER else len(ORDER))
    rows = [(key, quantiles(groups[key])) for key in sorted(groups, key=order)]
    print("duration_s,profile,strategy,cells,min_N,p25_N,median_N,p75_N,max_N")
    for key, q in rows:
        print(",".join([f"{key[0]:g}", key[1], key[2], str(len(groups[key]))] +
                       [f"{v:.3f}" for v in q]))
    if refused:
        print(f"({refused} cells did not run: left out)", file=sys.stderr)
    with open(argv[2], "w", encoding="utf-8") as figure:
        figure.write(svg_figure(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
