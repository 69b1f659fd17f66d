#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# An install as an operator gets it: staged into DESTDIR with prefix /usr, run from another
# folder with no help from the build or source tree's paths. It must find its configs in
# share/nacelle (shown by a broken staged config that breaks it), answer --version, run the
# paper's move headless and a nacelle-rt + nacelle-ctl session, and ship man pages, the
# desktop entry (valid) and the real-time limits.
# usage: install_test.sh BUILD_DIR
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'kill "$rt" 2>/dev/null || true; rm -rf "$work"' EXIT
rt=
stage="$work/stage"
fail() { echo "install_test: $*" >&2; exit 1; }

DESTDIR="$stage" cmake --install "$build" --prefix /usr >"$work/install.log" 2>&1 ||
  { cat "$work/install.log"; fail "cmake --install failed"; }
bin="$stage/usr/bin"
share="$stage/usr/share"
for f in "$bin/nacelle" "$bin/nacelle-rt" "$bin/nacelle-ctl" "$bin/nacelle-sim" \
         "$share/nacelle/robots/archi.yaml" "$share/nacelle/robots/dextar.yaml" \
         "$share/applications/nacelle.desktop" "$share/icons/hicolor/scalable/apps/nacelle.svg" \
         "$share/man/man1/nacelle.1" "$share/man/man1/nacelle-rt.1" \
         "$share/man/man1/nacelle-ctl.1" "$share/man/man1/nacelle-sim.1" \
         "$share/doc/nacelle/LICENSE" "$share/doc/nacelle/copyright" \
         "$stage/etc/security/limits.d/99-nacelle-realtime.conf" \
         "$stage/lib/systemd/system/nacelle-rt@.service"; do
  [ -e "$f" ] || fail "not installed: ${f#"$stage"}"
done
grep -q '^@nacelle .*rtprio *95' "$stage/etc/security/limits.d/99-nacelle-realtime.conf" ||
  fail "limits.d: no rtprio 95 for the nacelle group"
desktop-file-validate "$share/applications/nacelle.desktop" || fail "desktop entry not valid"
grep -q 'nacelle-rt' "$share/man/man1/nacelle-rt.1" || fail "man page of nacelle-rt is empty"

mkdir "$work/elsewhere"
cd "$work/elsewhere"
unset NACELLE_RESOURCE_DIR || true
export QT_QPA_PLATFORM=offscreen XDG_RUNTIME_DIR="$work"

version=$(sed -n 's/^project(nacelle VERSION \([0-9.]*\).*/\1/p' "$here/../../CMakeLists.txt")
for p in nacelle nacelle-rt nacelle-ctl nacelle-sim; do
  out=$("$bin/$p" --version 2>/dev/null) || fail "$p --version failed"
  echo "$out" | grep -q "$version" || fail "$p --version printed '$out', not $version"
done

# The installed config is the one read: break it, and the program says so, naming it.
cp "$share/nacelle/robots/archi.yaml" "$work/archi.yaml.good"
echo "this: [is not: a robot" >"$share/nacelle/robots/archi.yaml"
if "$bin/nacelle-sim" run archi-paper --json >"$work/broken.out" 2>&1; then
  fail "nacelle-sim ran with a broken installed config: it did not read share/nacelle"
fi
grep -q "$share/nacelle/robots/archi.yaml" "$work/broken.out" ||
  { cat "$work/broken.out"; fail "the error does not name the installed config"; }
cp "$work/archi.yaml.good" "$share/nacelle/robots/archi.yaml"

"$bin/nacelle-sim" run archi-paper --json >"$work/sim.json" 2>"$work/sim.err" ||
  { cat "$work/sim.err"; fail "nacelle-sim run archi-paper failed"; }
grep -q '"min-inf"' "$work/sim.json" || fail "nacelle-sim printed no min-inf result"
"$bin/nacelle-sim" check program "$share/nacelle/programs/archi-pick-and-back.yaml" >/dev/null ||
  fail "the installed example program does not check"

name="install-test-$$"
"$bin/nacelle-rt" --name "$name" --priority 0 --cpu -1 >"$work/rt.log" 2>&1 &
rt=$!
ctl() { "$bin/nacelle-ctl" --name "$name" "$@"; }
up=0
for _ in $(seq 1 100); do
  if ctl status >/dev/null 2>&1; then up=1; break; fi
  sleep 0.05
done
[ "$up" = 1 ] || { cat "$work/rt.log"; fail "the installed nacelle-rt did not come up"; }
ctl enable >/dev/null || fail "enable refused"
ctl preset archi-paper >"$work/preset.out" 2>&1 || { cat "$work/preset.out"; fail "preset failed"; }
ctl disable >/dev/null || fail "disable refused"
kill -TERM "$rt"
wait "$rt" || { cat "$work/rt.log"; fail "nacelle-rt did not exit 0 on SIGTERM"; }
rt=
echo "install_test: staged install found its configs, ran headless and a real-time session"
