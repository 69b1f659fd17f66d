#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# The Debian package: built by CPack from the build folder, it holds the programs, the
# configs, the desktop entry, the man pages and the real-time limits, and declares the
# runtime libraries it needs.
# usage: package_test.sh BUILD_DIR
set -eu
build=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "package_test: $*" >&2; exit 1; }

(cd "$build" && cpack -G DEB -B "$work" >"$work/cpack.log" 2>&1) ||
  { cat "$work/cpack.log"; fail "cpack -G DEB failed"; }
deb=$(ls "$work"/nacelle_*.deb 2>/dev/null | head -n 1)
[ -n "$deb" ] || { cat "$work/cpack.log"; fail "no nacelle_*.deb"; }
dpkg-deb --contents "$deb" >"$work/contents"
for f in ./usr/bin/nacelle ./usr/bin/nacelle-rt ./usr/bin/nacelle-ctl ./usr/bin/nacelle-sim \
         ./usr/share/nacelle/robots/archi.yaml ./usr/share/nacelle/robots/dextar.yaml \
         ./usr/share/nacelle/programs/archi-pick-and-back.yaml \
         ./usr/share/applications/nacelle.desktop \
         ./usr/share/icons/hicolor/scalable/apps/nacelle.svg \
         ./usr/share/man/man1/nacelle.1 ./usr/share/man/man1/nacelle-rt.1 \
         ./usr/share/man/man1/nacelle-ctl.1 ./usr/share/man/man1/nacelle-sim.1 \
         ./usr/share/doc/nacelle/copyright ./usr/share/doc/nacelle/LICENSE \
         ./etc/security/limits.d/99-nacelle-realtime.conf \
         ./lib/systemd/system/nacelle-rt@.service; do
  grep -q " $f\$" "$work/contents" || { cat "$work/contents"; fail "the package lacks $f"; }
done
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libqt6widgets6 libyaml-cpp0.7 libqcustomplot; do
  echo "$depends" | grep -q "$lib" || fail "Depends lacks $lib: $depends"
done
dpkg-deb -I "$deb" postinst >/dev/null || fail "no postinst (the nacelle group)"
echo "package_test: $(basename "$deb"), $(wc -l <"$work/contents") entries; Depends: $depends"
