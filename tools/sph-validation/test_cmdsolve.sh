#!/usr/bin/env bash
# End-to-end checks of cmdsolve with the sph plugin (run by ctest; needs
# MPIEXEC, CMDSOLVE, SPH_MODEL and CMDHUB_PLUGIN_PATH in the environment).
#   test_cmdsolve.sh poiseuille WORKDIR [NP]   model -> mpirun -np NP cmdsolve -> compare
#   test_cmdsolve.sh errors WORKDIR [NP]       bad input gives one line and exit 1 (2 for usage errors)
#   test_cmdsolve.sh series WORKDIR [NP]       a 1 s Poiseuille run with 3 snapshots in WORKDIR/run,
#                                              for the ParaView check of its snapshots.xmf
#   test_cmdsolve.sh old_spelling WORKDIR      case files with the keys' old snake_case spellings
#                                              still run, with one warning line per old key
# (errors: without NP cmdsolve runs as a single process, with NP under mpirun -q)
set -u
here=$(cd "$(dirname "$0")" && pwd)
what=$1 work=$2 np=${3:-}
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

if [ "$what" = poiseuille ]; then
  "$SPH_MODEL" make poiseuille --d0 1 --output "$work/model.h5" || fail "model"
  "$MPIEXEC" -np "${np:-1}" --oversubscribe "$CMDSOLVE" --solver sph --model "$work/model.h5" \
      --case "$here/cases/poiseuille.ini" --output "$work/run" --sph.time.end 20 || fail "cmdsolve exit $?"
  for f in report.json snapshots.xmf snapshots/snap_000000.h5 snapshots/snap_000002.h5; do
    [ -f "$work/run/$f" ] || fail "missing $f"
  done
  grep -q '"fluid_particle_steps_per_second"' "$work/run/report.json" || fail "report.json has no sph figures"
  grep -q "\"ranks\": ${np:-1}," "$work/run/report.json" || fail "report.json does not say ${np:-1} ranks"
  "$SPH_MODEL" compare poiseuille "$work/run" --csv "$work/poiseuille.csv" --max-error 0.01 || fail "error above 1 %"
  grep -q '"max_speed_exceeded": false' "$work/run/report.json" || fail "max_speed_exceeded should be false"
  # A max_speed below the flow's (0.41 m/s at t = 20 s) is said once, on stdout, and in the report.
  "$MPIEXEC" -np "${np:-1}" --oversubscribe "$CMDSOLVE" --solver sph --model "$work/model.h5" \
      --case "$here/cases/poiseuille.ini" --output "$work/slow" --sph.time.end 20 --sph.fluid.max-speed 0.2 \
      --sph.time.dt 0.0125 >"$work/slow.out" || fail "cmdsolve (max_speed 0.2) exit $?"
  [ "$(grep -c 'warning: max|v|' "$work/slow.out")" -eq 1 ] || fail "no single max_speed warning"
  grep -q '"max_speed_exceeded": true' "$work/slow/report.json" || fail "max_speed_exceeded should be true"
  echo "PASS"
  exit 0
fi

if [ "$what" = series ]; then
  # 54 boundary + 180 fluid particles (sph-validation-model's d0 = 1 m channel),
  # snapshots at t = 0, 0.5 and 1 s; on NP ranks the collective writer makes them.
  "$SPH_MODEL" make poiseuille --d0 1 --output "$work/model.h5" >/dev/null || fail "model"
  "$MPIEXEC" -np "${np:-1}" --oversubscribe "$CMDSOLVE" --solver sph --model "$work/model.h5" \
      --case "$here/cases/poiseuille.ini" --output "$work/run" --sph.time.end 1 --sph.time.output-every 0.5 \
      >"$work/run.out" || { cat "$work/run.out"; fail "cmdsolve exit $?"; }
  for f in snapshots.xmf snapshots/snap_000000.h5 snapshots/snap_000001.h5 snapshots/snap_000002.h5; do
    [ -f "$work/run/$f" ] || fail "missing $f"
  done
  [ ! -e "$work/run/snapshots/snap_000003.h5" ] || fail "more than 3 snapshots"
  echo "PASS"
  exit 0
fi

if [ "$what" = old_spelling ]; then
  # Issue 15: the case keys are kebab-case; a case file of before the rename
  # (output_every, max_speed, ...) runs as it did, the same snapshots, with
  # one 'warning:' line for each old key on stderr (and in the report).
  "$SPH_MODEL" make poiseuille --d0 1 --output "$work/model.h5" >/dev/null || fail "model"
  solve() {  # case, run folder
    "$CMDSOLVE" --solver sph --model "$work/model.h5" --case "$1" --output "$work/$2" --sph.time.end 1 \
        >"$work/$2.out" 2>"$work/$2.err" || { cat "$work/$2.err"; fail "cmdsolve ($2) exit $?"; }
  }
  solve "$here/cases/poiseuille.ini" new
  [ ! -s "$work/new.err" ] || { cat "$work/new.err"; fail "the kebab-case case file gives warnings"; }
  # One old key: one line.
  sed 's/^output-every *=/output_every =/' "$here/cases/poiseuille.ini" >"$work/one_old.ini"
  grep -q '^output_every' "$work/one_old.ini" || fail "one_old.ini has no old key"
  solve "$work/one_old.ini" one_old
  [ "$(wc -l <"$work/one_old.err")" -eq 1 ] || { cat "$work/one_old.err"; fail "one old key: not one line"; }
  grep -qF "cmdsolve: warning: sph: 'time.output_every' is the old spelling of 'time.output-every'" \
      "$work/one_old.err" || { cat "$work/one_old.err"; fail "one old key: not the warning"; }
  grep -q '"warnings"' "$work/one_old/report.json" || fail "one old key: no warnings in report.json"
  # Every key in its old spelling (the case file as it was): one line for each
  # distinct old key ([boundary.1] and [boundary.2] wall_point are two).
  perl -pe 's/^([a-z0-9]+(?:-[a-z0-9]+)+)(\s*=)/($k = $1) =~ tr{-}{_}; "$k$2"/e' "$here/cases/poiseuille.ini" >"$work/all_old.ini"
  old=$(grep -cE '^[a-z0-9]+(_[a-z0-9]+)+ *=' "$work/all_old.ini")
  [ "$old" -ge 8 ] || fail "all_old.ini has only $old old keys"
  solve "$work/all_old.ini" all_old
  [ "$(grep -c 'is the old spelling of' "$work/all_old.err")" -eq "$old" ] || { cat "$work/all_old.err"; fail "all old: not $old warning lines"; }
  [ "$(wc -l <"$work/all_old.err")" -eq "$old" ] || { cat "$work/all_old.err"; fail "all old: other lines on stderr"; }
  for k in 0 1; do
    cmp -s "$work/new/snapshots/snap_00000$k.h5" "$work/all_old/snapshots/snap_00000$k.h5" ||
      h5diff -q "$work/new/snapshots/snap_00000$k.h5" "$work/all_old/snapshots/snap_00000$k.h5" ||
      fail "snapshot $k differs between the old and the new spelling"
  done
  echo "PASS"
  exit 0
fi

# errors: each must exit 1 (WANT=2 for usage errors: an unknown key, a bad
# value) with exactly one line on stderr, starting "cmdsolve: error:".
"$SPH_MODEL" make poiseuille --d0 1 --output "$work/model.h5" >/dev/null || fail "model"
check() {  # name, expected text, cmdsolve args...
  local name=$1 text=$2; shift 2
  # (timeout: an error one rank sees must not leave the others waiting; 124 = it hung)
  if [ -n "$np" ]; then
    timeout 120 "$MPIEXEC" -q -np "$np" --oversubscribe "$CMDSOLVE" "$@" >"$work/$name.out" 2>"$work/$name.err"
  else
    timeout 120 "$CMDSOLVE" "$@" >"$work/$name.out" 2>"$work/$name.err"
  fi
  local rc=$?
  [ $rc -eq "${WANT:-1}" ] || fail "$name: exit $rc, expected ${WANT:-1}"
  [ "$(wc -l <"$work/$name.err")" -eq 1 ] || { cat "$work/$name.err"; fail "$name: not one line"; }
  grep -q '^cmdsolve: error: ' "$work/$name.err" || fail "$name: no 'cmdsolve: error:' prefix"
  grep -qF -- "$text" "$work/$name.err" || { cat "$work/$name.err"; fail "$name: message lacks '$text'"; }
}
printf '[fluid]\nrho0 = 1000\nrh0 = 3\n' >"$work/unknown.ini"
WANT=2 check unknown_key "unknown.ini: unknown key 'fluid.rh0'; valid keys of sph: time.end" \
  --solver sph --model "$work/model.h5" --case "$work/unknown.ini" --output "$work/r1"
printf '[time]\nend = soon\n' >"$work/badvalue.ini"
WANT=2 check bad_value "badvalue.ini" --solver sph --model "$work/model.h5" --case "$work/badvalue.ini" --output "$work/r2"
check no_model "nothere.h5" --solver sph --model "$work/nothere.h5" --case "$here/cases/poiseuille.ini" --output "$work/r3"
check no_solver "no solver plugin named 'nosuch'" --solver nosuch --model "$work/model.h5" --case "$here/cases/poiseuille.ini" --output "$work/r4"
WANT=2 check bad_cli_key "unknown key 'time.ends'" --solver sph --model "$work/model.h5" --case "$here/cases/poiseuille.ini" \
  --output "$work/r5" --sph.time.ends 3
# A fault: a step 100 times too long blows the run up; the line names the step and particle.
check fault "last good snapshot" --solver sph --model "$work/model.h5" --case "$here/cases/poiseuille.ini" \
  --output "$work/r6" --sph.time.dt 2.0 --sph.time.end 400
grep -q "particle id" "$work/fault.err" || fail "fault: no particle named"
[ -f "$work/r6/snapshots/snap_000000.h5" ] || fail "fault: first snapshot not kept"
# An output folder that cannot be made (under a file).
check bad_output "cannot create the output folder" --solver sph --model "$work/model.h5" \
  --case "$here/cases/poiseuille.ini" --output "$work/model.h5/run"
# A snapshot rank 0 cannot finish (its sidecar's name is taken by a folder):
# one line naming it, every rank stops, and no snapshot is left without its sidecar.
mkdir -p "$work/r7/snapshots/snap_000001.h5.xmf"
check unwritable_snapshot "snap_000001.h5.xmf" --solver sph --model "$work/model.h5" \
  --case "$here/cases/poiseuille.ini" --output "$work/r7" --sph.time.end 1 --sph.time.output-every 0.5
[ -f "$work/r7/snapshots/snap_000000.h5" ] || fail "unwritable_snapshot: first snapshot not kept"
[ ! -e "$work/r7/snapshots/snap_000001.h5" ] || fail "unwritable_snapshot: a snapshot without its sidecar was left"
# The tsunami forcing's bad input (issue 17 item 8): one line naming the file
# and line (or the key), exit 1, before the first step (no output folder).
printf 't,eta\n0,0\n100,0\n' >"$work/still.csv"
printf 't,eta\n0,0\n1,0.1\n2,nan\n' >"$work/nan.csv"
printf 't,eta\n0,0\n1,0.1\n1,0.2\n' >"$work/dup.csv"
printf 't,x\n0,0\n0.5,0.1\n' >"$work/short.csv"
grep -v '^periodic' "$here/cases/poiseuille.ini" >"$work/open_x.ini"  # the channel, x not periodic
forcing_case() {  # name, sections...
  local name=$1; shift
  { cat "$work/open_x.ini"; printf '%b' "$@"; } >"$work/$name.ini"
}
forcing_case inflow_periodic '[domain]\nperiodic = x y\n[inflow.sea]\nside = x-\nseries = '"$work"'/still.csv\n'
WANT=2 check inflow_periodic "inflow.sea.side: side x- is on a periodic axis" --solver sph --model "$work/model.h5" \
  --case "$work/inflow_periodic.ini" --output "$work/f1" --sph.forces.gravity "0 0 -9.81"
forcing_case inflow_nan '[domain]\nperiodic = y\n[inflow.sea]\nside = x-\nseries = '"$work"'/nan.csv\n'
check inflow_nan "nan.csv line 4: value 1: 'nan' is not a finite number" --solver sph --model "$work/model.h5" \
  --case "$work/inflow_nan.ini" --output "$work/f2" --sph.forces.gravity "0 0 -9.81"
forcing_case inflow_times '[domain]\nperiodic = y\n[inflow.sea]\nside = x-\nseries = '"$work"'/dup.csv\n'
check inflow_times "dup.csv line 4: time 1 does not come after 1 (line 3): times must increase" --solver sph \
  --model "$work/model.h5" --case "$work/inflow_times.ini" --output "$work/f3" --sph.forces.gravity "0 0 -9.81"
forcing_case inflow_dry '[domain]\nperiodic = y\n[inflow.sea]\nside = x-\nseries = '"$work"'/still.csv\nstill-water-level = -5\n'
check inflow_dry "inflow.sea: side x-: no water below the still-water level -5 m" --solver sph --model "$work/model.h5" \
  --case "$work/inflow_dry.ini" --output "$work/f4" --sph.forces.gravity "0 0 -9.81"
forcing_case paddle_short '[domain]\nperiodic = x y\n[paddle.p]\ngroup = 1\ntrajectory = '"$work"'/short.csv\n'
check paddle_short "short.csv line 3: the trajectory ends at t = 0.5 s, before the run does (time.end = 1 s)" \
  --solver sph --model "$work/model.h5" --case "$work/paddle_short.ini" --output "$work/f5" \
  --sph.forces.gravity "0 0 -9.81" --sph.time.end 1
for k in 1 2 3 4 5; do [ ! -e "$work/f$k/snapshots" ] || fail "forcing error $k: snapshots were written"; done
"$CMDSOLVE" --help-plugin sph --plugin-path "$CMDHUB_PLUGIN_PATH" >"$work/help.out" || fail "--help-plugin"
grep -q "time.end <real> (default 1)" "$work/help.out" || fail "--help-plugin lacks time.end with its default"
echo "PASS"
