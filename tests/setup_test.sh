#!/usr/bin/env bash
# tools/setup (issue 15): its package groups, and how it gets root: apt-get
# directly as root, through sudo only when packages are missing and sudo is
# there, else one clear line naming the packages. apt-get, sudo, id and
# dpkg-query are stubs here, so nothing is installed.
#   setup_test.sh SOURCE_DIR
set -u
setup=$1/tools/setup
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Groups: running needs no ParaView, compiler for fuzzing, GDAL, GMock or Google Benchmark.
"$setup" --print >"$tmp/run" || fail "--print"
for p in cmake libhdf5-openmpi-dev openmpi-bin libfmt-dev libproj-dev; do
  grep -qx "$p" "$tmp/run" || fail "run lacks $p"
done
for p in paraview python3-paraview clang gdal-bin libgmock-dev libgtest-dev libbenchmark-dev gmt xvfb; do
  grep -qx "$p" "$tmp/run" && fail "run installs $p"
done
"$setup" --print pictures >"$tmp/pictures"
grep -qx paraview "$tmp/pictures" && grep -qx python3-matplotlib "$tmp/pictures" || fail "pictures group"
grep -qx libgtest-dev "$tmp/pictures" && fail "pictures installs libgtest-dev"
"$setup" --print test >"$tmp/test"
for p in cmake libgtest-dev gdal-bin clang paraview; do grep -qx "$p" "$tmp/test" || fail "test lacks $p"; done
grep -qx libbenchmark-dev "$tmp/test" && fail "test installs libbenchmark-dev"
"$setup" --print --bench >"$tmp/bench"
grep -qx libbenchmark-dev "$tmp/bench" && grep -qx gmt "$tmp/bench" || fail "--bench group"
"$setup" --print nonsense 2>"$tmp/err" && fail "an unknown group was taken"
grep -q "unknown argument 'nonsense'" "$tmp/err" || fail "unknown group message"

# Stubs: a PATH with the few tools setup uses, and fakes that record their calls.
mkdir -p "$tmp/bin"
for t in bash env grep cat dirname; do ln -s "$(command -v $t)" "$tmp/bin/$t"; done
cat >"$tmp/bin/dpkg-query" <<'STUB'
#!/bin/sh
# installed: everything but the packages named in $MISSING
for a; do pkg=$a; done
for m in $MISSING; do [ "$m" = "$pkg" ] && exit 1; done
printf 'install ok installed'
STUB
printf '#!/bin/sh\necho "apt-get $*" >>"$CALLS"\n' >"$tmp/bin/apt-get"
printf '#!/bin/sh\necho "id $*" >/dev/null; echo "$FAKE_UID"\n' >"$tmp/bin/id"
chmod +x "$tmp/bin/"*
run() {  # uid, with_sudo, missing packages; runs setup --deps under the stubs
  rm -f "$tmp/calls"; touch "$tmp/calls"
  rm -f "$tmp/bin/sudo"
  [ "$2" = yes ] && printf '#!/bin/sh\necho "sudo $*" >>"$CALLS"\n' >"$tmp/bin/sudo" && chmod +x "$tmp/bin/sudo"
  env -i PATH="$tmp/bin" CALLS="$tmp/calls" FAKE_UID="$1" MISSING="$3" bash "$setup" --deps >"$tmp/out" 2>"$tmp/err"
}
run 0 no "libfmt-dev"; rc=$?
[ $rc -eq 0 ] || { cat "$tmp/err"; fail "root: exit $rc"; }
grep -q "^apt-get .*install .*libfmt-dev" "$tmp/calls" || { cat "$tmp/calls"; fail "root: no apt-get install"; }
grep -q sudo "$tmp/calls" && fail "root used sudo"
run 1000 yes "libfmt-dev cmake"; rc=$?
[ $rc -eq 0 ] || fail "user with sudo: exit $rc"
grep -q "^sudo apt-get .*install .*cmake libfmt-dev" "$tmp/calls" || { cat "$tmp/calls"; fail "user with sudo: no sudo apt-get"; }
run 1000 yes ""; rc=$?
[ $rc -eq 0 ] || fail "nothing missing: exit $rc"
[ -s "$tmp/calls" ] && { cat "$tmp/calls"; fail "nothing missing, yet apt-get or sudo ran"; }
run 1000 no "libfmt-dev"; rc=$?
[ $rc -eq 1 ] || fail "user without sudo: exit $rc, expected 1"
[ -s "$tmp/calls" ] && fail "user without sudo: something ran"
[ "$(wc -l <"$tmp/err")" -eq 1 ] || { cat "$tmp/err"; fail "user without sudo: not one line"; }
grep -q "missing.*libfmt-dev.*as root" "$tmp/err" || { cat "$tmp/err"; fail "user without sudo: message"; }
echo PASS
