#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# The layer check passes on Nacelle's tree and fails, naming the file and the arrow, on a tree
# where the plant includes an experiment and the machine includes the console.
set -eu
source_dir=$1
check=$source_dir/cmake/check_layers.cmake
cmake -DNACELLE_SOURCE_DIR="$source_dir" -P "$check" >/dev/null

tree=$(mktemp -d)
trap 'rm -rf "$tree"' EXIT
mkdir -p "$tree/core/plant" "$tree/core/experiment" "$tree/rt/machine" "$tree/ui/panels" \
         "$tree/core/robots"
printf '#include "robots/r.hpp"\n#include "experiment/e.hpp"\n' > "$tree/core/plant/p.cpp"
printf '#include "panels/jog_panel.hpp"\n' > "$tree/rt/machine/m.cpp"
printf '#include "plant/p.hpp"\n' > "$tree/core/experiment/e.cpp"  # allowed
printf '// nothing\n' > "$tree/ui/panels/jog_panel.hpp"
if cmake -DNACELLE_SOURCE_DIR="$tree" -P "$check" > "$tree/out.txt" 2>&1; then
  echo "a wrong arrow passed the check"; exit 1
fi
for expected in 'core/plant/p.cpp: #include "experiment/e.hpp" (layer plant -> experiment' \
                'rt/machine/m.cpp: #include "panels/jog_panel.hpp" (layer machine -> ui'; do
  grep -qF "$expected" "$tree/out.txt" || { echo "missing: $expected"; cat "$tree/out.txt"; exit 1; }
done
if grep -q 'core/experiment/e.cpp' "$tree/out.txt"; then
  echo "an allowed arrow was reported"; cat "$tree/out.txt"; exit 1
fi
echo "layers: the check holds and catches wrong arrows"
