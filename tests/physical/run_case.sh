#!/usr/bin/env bash
# One physical-check case through the real chain (run by ctest; needs MPIEXEC,
# CMDSOLVE, CMDCONVERT, PHYSICAL_CASE and CMDHUB_PLUGIN_PATH in the environment):
#   CMD file (physical-case make) -> cmdconvert --from cmd --to particles
#   -> mpirun -np RANKS cmdsolve --solver sph -> physical-case check
#
#   run_case.sh city RANKS WORKDIR
#       checks (a) and (b) on the small city; then shows that the checks fail
#       on tampered copies of the run (a fluid particle deleted in the middle of
#       the water, with and without a matching removal count).
#   run_case.sh two-buildings RANKS WORKDIR
#       checks (a), (b) and (c): over building 1 (low), around building 2
#       (tall); then that (c) fails with the roles swapped.
#   run_case.sh no-tall-building RANKS WORKDIR
#       the two-building case with the tall building's boundary particles
#       taken out of the model (the CMD file still has it): check (a) must
#       fail, naming building 2.
#   run_case.sh cut-buildings RANKS WORKDIR
#       checks (a) and (b) on a model cut out of the grids through building 1,
#       periodic across the cut; then the same model with the cut side left
#       open as the writer before issue 15 item 3 made it (physical-case
#       clip-edges, on the simple cubic lattice whose column rule it
#       re-applies): check (a) must fail, naming building 1.
# PHYSICAL_KEEP=1 keeps the snapshots (otherwise deleted when the test passes).
# Extra cmdsolve options (e.g. --sph.time.end 1) may follow WORKDIR.
set -u
here=$(cd "$(dirname "$0")" && pwd)
what=$1 ranks=$2 work=$3
shift 3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
for v in MPIEXEC CMDSOLVE CMDCONVERT PHYSICAL_CASE; do
  [ -n "${!v:-}" ] || fail "$v is not set"
done

case $what in
  city) gen=city ini=city.ini ;;
  two-buildings | no-tall-building) gen=two-buildings ini=two_buildings.ini ;;
  cut-buildings) gen=cut-buildings ini=cut_buildings.ini ;;
  *) fail "unknown case '$what'" ;;
esac

"$PHYSICAL_CASE" make $gen --output "$work/case.cmd.h5" || fail "make $gen"
opts=$("$PHYSICAL_CASE" make $gen --output "$work/case.cmd.h5" --print-particle-options) || fail "make options"
# shellcheck disable=SC2086
"$CMDCONVERT" --from cmd --to particles --input "$work/case.cmd.h5" --output "$work/model.h5" $opts \
    --report "$work/convert.json" || fail "cmdconvert exit $?"
model=$work/model.h5
if [ "$what" = no-tall-building ]; then
  "$PHYSICAL_CASE" strip-group "$work/model.h5" "$work/model-no-2.h5" 2 || fail "strip-group"
  model=$work/model-no-2.h5
fi

start=$(date +%s)
"$MPIEXEC" -np "$ranks" --oversubscribe "$CMDSOLVE" --solver sph --model "$model" \
    --case "$here/$ini" --output "$work/run" "$@" || fail "cmdsolve exit $?"
echo "cmdsolve: $(( $(date +%s) - start )) s wall on $ranks rank(s)"

# The check reads the model the run started from (for no-tall-building, the
# one without building 2) and the CMD file (which always has both buildings).
check() { "$PHYSICAL_CASE" check --cmd "$work/case.cmd.h5" --model "$model" "$@"; }
case $what in
  city)
    check --run "$work/run" || fail "physical checks"
    # The checks must catch a particle lost inside the water:
    "$PHYSICAL_CASE" tamper "$work/run" "$work/tampered-drop" drop || fail "tamper"
    check --run "$work/tampered-drop" >"$work/tampered-drop.out" && { cat "$work/tampered-drop.out"; fail "a dropped particle went unnoticed"; }
    grep -q '^FAIL (b) fluid particles' "$work/tampered-drop.out" || { cat "$work/tampered-drop.out"; fail "the count check did not catch the dropped particle"; }
    "$PHYSICAL_CASE" tamper "$work/run" "$work/tampered-count" drop-and-count || fail "tamper"
    check --run "$work/tampered-count" >"$work/tampered-count.out" && { cat "$work/tampered-count.out"; fail "a dropped particle counted as removed went unnoticed"; }
    grep -q '^FAIL (b) every vanished particle was within reach of an open side' "$work/tampered-count.out" ||
      { cat "$work/tampered-count.out"; fail "the open-side check did not catch the particle removed inside the water"; }
    echo "controls: a particle deleted inside the water fails (b) (count), and so it does when counted as removed (open sides)"
    rm -rf "$work/tampered-drop" "$work/tampered-count"
    ;;
  two-buildings)
    check --run "$work/run" --over 1 --around 2 || fail "physical checks"
    # With the roles swapped, (c) must fail: the water goes over the low one, not the tall one.
    check --run "$work/run" --over 2 --around 1 >"$work/swapped.out" && { cat "$work/swapped.out"; fail "(c) passes with the roles swapped"; }
    grep -q '^FAIL (c) over building 2' "$work/swapped.out" && grep -q '^FAIL (c) around building 1' "$work/swapped.out" ||
      { cat "$work/swapped.out"; fail "(c) with the roles swapped did not fail where expected"; }
    echo "control: with the roles swapped (over 2, around 1) check (c) fails"
    ;;
  no-tall-building)
    check --run "$work/run" >"$work/check.out" && { cat "$work/check.out"; fail "water in the missing building went unnoticed"; }
    cat "$work/check.out"
    grep -q '^FAIL (a) no fluid particle inside.*inside building 2' "$work/check.out" ||
      fail "check (a) did not name building 2"
    grep -q '^FAILED: 1 check' "$work/check.out" || fail "checks other than (a) failed"
    echo "control: with building 2's boundary particles removed, check (a) fails naming building 2"
    ;;
  cut-buildings)
    check --run "$work/run" || fail "physical checks"
    # Control: the cut side open, as the writer left it before; the water must get into building 1.
    # clip-edges re-applies the paper's column rule, so the control is made on the simple cubic lattice.
    # shellcheck disable=SC2086
    "$CMDCONVERT" --from cmd --to particles --input "$work/case.cmd.h5" --output "$work/model-sc.h5" $opts \
        --particles.lattice sc --report "$work/convert-sc.json" >/dev/null || fail "cmdconvert (sc) exit $?"
    "$PHYSICAL_CASE" clip-edges "$work/model-sc.h5" "$work/model-open.h5" || fail "clip-edges"
    "$MPIEXEC" -np "$ranks" --oversubscribe "$CMDSOLVE" --solver sph --model "$work/model-open.h5" \
        --case "$here/$ini" --output "$work/run-open" "$@" >"$work/run-open.out" || { cat "$work/run-open.out"; fail "cmdsolve (open shell) exit"; }
    "$PHYSICAL_CASE" check --cmd "$work/case.cmd.h5" --model "$work/model-open.h5" --run "$work/run-open" >"$work/check-open.out" &&
      { cat "$work/check-open.out"; fail "water in the open shell of the cut building went unnoticed"; }
    grep '^FAIL' "$work/check-open.out"
    grep -q '^FAIL (a) no fluid particle inside.*inside building 1' "$work/check-open.out" ||
      { cat "$work/check-open.out"; fail "check (a) did not name building 1 with its cut side open"; }
    echo "control: with building 1's cut side open (the writer before issue 15 item 3), check (a) fails naming building 1"
    [ "${PHYSICAL_KEEP:-0}" = 1 ] || rm -rf "$work/run-open/snapshots" "$work/run-open/snapshots.xmf"
    ;;
esac
[ "${PHYSICAL_KEEP:-0}" = 1 ] || rm -rf "$work/run/snapshots" "$work/run/snapshots.xmf"
echo "PASS"
