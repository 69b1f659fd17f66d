#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Every source file states its licence (an SPDX line in its first three lines), the licence's
# text is at the root, and every program says it in --version. Usage: licence_check.sh SOURCE BUILD
set -eu
source_dir=$1
build_dir=$2
missing=$(find "$source_dir/app" "$source_dir/core" "$source_dir/rt" "$source_dir/ui" \
  "$source_dir/tests" "$source_dir/cmake" "$source_dir/.ci" \
  \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.sh' -o -name '*.py' \
     -o -name 'CMakeLists.txt' -o -name '*.cmake' -o -name run -o -name install-deps \) \
  -type f -exec sh -c 'head -3 "$1" | grep -q "SPDX-License-Identifier: GPL-3.0-or-later" || echo "$1"' _ {} \;)
if [ -n "$missing" ]; then
  echo "no SPDX line in:"; echo "$missing"; exit 1
fi
grep -q "GNU GENERAL PUBLIC LICENSE" "$source_dir/LICENSE" || { echo "LICENSE is not the GPL"; exit 1; }
for program in nacelle-rt nacelle-ctl nacelle-sim; do
  "$build_dir/app/$program" --version | grep -q "GPL-3.0-or-later" ||
    { echo "$program --version does not state the licence"; exit 1; }
done
QT_QPA_PLATFORM=offscreen "$build_dir/app/nacelle" --version | grep -q "GPL-3.0-or-later" ||
  { echo "nacelle --version does not state the licence"; exit 1; }
echo "licence stated everywhere"
