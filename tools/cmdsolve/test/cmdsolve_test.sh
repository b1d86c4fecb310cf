#!/usr/bin/env bash
# cmdsolve as a user runs it, with the probe solver (probe_solver.cpp, which
# meets the other ranks in a collective at once): exit codes (2 for usage
# errors, 1 for failures), one error line, --report, old spellings of keys,
# and errors that only one rank sees: each case under `timeout`, so that a
# rank left waiting for the others fails the test instead of hanging it.
#   cmdsolve_test.sh WORKDIR [NP]     (env: CMDSOLVE, MPIEXEC, PROBE_DIR)
set -u
work=$1 np=${2:-1}
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
solve() {  # out-name, cmdsolve args... (rank-specific words: RANK is replaced by the rank)
  local name=$1; shift
  timeout 60 "$MPIEXEC" -q -np "$np" --oversubscribe bash -c \
    'r=${OMPI_COMM_WORLD_RANK:-0}; a=(); for w in "$@"; do a+=("${w//RANK/$r}"); done; exec "$CMDSOLVE" "${a[@]}"' \
    _ --plugin-path "$PROBE_DIR" "$@" >"$work/$name.out" 2>"$work/$name.err"
}
expect() {  # name, rc, text on stderr
  local name=$1 want=$2 text=$3 rc
  rc=$(cat "$work/$name.rc")
  [ "$rc" -ne 124 ] || fail "$name: timed out (a rank was left waiting)"
  [ "$rc" -eq "$want" ] || { cat "$work/$name.err"; fail "$name: exit $rc, expected $want"; }
  [ "$(wc -l <"$work/$name.err")" -eq 1 ] || { cat "$work/$name.err"; fail "$name: not one line on stderr"; }
  grep -qF -- "$text" "$work/$name.err" || { cat "$work/$name.err"; fail "$name: stderr lacks '$text'"; }
}
run_case() { local name=$1; shift; solve "$name" "$@"; echo $? >"$work/$name.rc"; }

echo x >"$work/model.h5"  # the probe does not read its model
printf '[run]\nstep-count = 3\n' >"$work/case.ini"
base=(--solver probe --model "$work/model.h5" --case "$work/case.ini")

# A run, and --report: the same report as RUN/report.json.
run_case ok "${base[@]}" --output "$work/run" --report "$work/r.json" --probe.run.label x
[ "$(cat "$work/ok.rc")" -eq 0 ] || { cat "$work/ok.err"; fail "ok: exit $(cat "$work/ok.rc")"; }
grep -q "probe: 3 steps on $np ranks" "$work/ok.out" || { cat "$work/ok.out"; fail "ok: no probe line"; }
[ -f "$work/run/report.json" ] && [ -f "$work/r.json" ] || fail "--report: a report is missing"
grep -q '"label": "x"' "$work/r.json" || fail "--report: not the run's report"

# Usage errors: exit 2 (as cmdconvert).
printf '[run]\nstep-cont = 3\n' >"$work/unknown.ini"
run_case unknown_key --solver probe --model "$work/model.h5" --case "$work/unknown.ini" --output "$work/r1"
expect unknown_key 2 "unknown.ini: unknown key 'run.step-cont'; valid keys of probe: run.step-count, run.label"
printf '[run]\nstep-count = many\n' >"$work/badvalue.ini"
run_case bad_value --solver probe --model "$work/model.h5" --case "$work/badvalue.ini" --output "$work/r2"
expect bad_value 2 "badvalue.ini: probe.run.step-count: 'many' is not an integer"
run_case bad_cli_key "${base[@]}" --output "$work/r3" --probe.run.steps 3
expect bad_cli_key 2 "command line: unknown key 'run.steps'"
run_case other_plugin "${base[@]}" --output "$work/r3" --sph.time.end 3
expect other_plugin 2 "option --sph.time.end: 'sph' is not the solver (probe)"
run_case missing --solver probe --case "$work/case.ini" --output "$work/r4"
expect missing 2 "--solver, --model, --case and --output are required"
run_case bad_flag "${base[@]}" --output "$work/r4" --frobnicate
expect bad_flag 2 "unrecognised option '--frobnicate'"
# Failures: exit 1.
run_case no_model --solver probe --model "$work/nothere.h5" --case "$work/case.ini" --output "$work/r5"
expect no_model 1 "nothere.h5: no such model file"
run_case no_solver --solver nosuch --model "$work/model.h5" --case "$work/case.ini" --output "$work/r6"
expect no_solver 1 "no solver plugin named 'nosuch'"

# The old spelling of a key (snake_case for kebab-case): taken, one warning line.
printf '[run]\nstep_count = 4\n' >"$work/old.ini"
run_case old_spelling --solver probe --model "$work/model.h5" --case "$work/old.ini" --output "$work/r7"
[ "$(cat "$work/old_spelling.rc")" -eq 0 ] || { cat "$work/old_spelling.err"; fail "old spelling: exit $(cat "$work/old_spelling.rc")"; }
grep -q "probe: 4 steps" "$work/old_spelling.out" || fail "old spelling: value not taken"
[ "$(cat "$work/old_spelling.err")" = "cmdsolve: warning: probe: 'run.step_count' is the old spelling of 'run.step-count'; it will stop working" ] \
  || { cat "$work/old_spelling.err"; fail "old spelling: not one warning line"; }
grep -q "old spelling of 'run.step-count'" "$work/r7/report.json" || fail "old spelling: warning not in the report"

# --help-plugin: an optional key is shown as such.
"$CMDSOLVE" --plugin-path "$PROBE_DIR" --help-plugin probe >"$work/help.out" || fail "--help-plugin"
grep -q "run.label <text> (optional)" "$work/help.out" || { cat "$work/help.out"; fail "--help-plugin: no (optional)"; }
grep -q "run.step-count <integer> (default 1)" "$work/help.out" || fail "--help-plugin: no default"

if [ "$np" -gt 1 ]; then
  # Issue 15: what only one rank sees. The model, the case file or the plugin
  # folder of the last rank is missing (a node without the shared disk): every
  # rank stops, one line names the file and the rank, exit 1, no hang.
  last=$((np - 1))
  cp "$work/model.h5" "$work/model_0.h5"; cp "$work/case.ini" "$work/case_0.ini"
  run_case model_one_rank --solver probe --model "$work/model_RANK.h5" --case "$work/case.ini" --output "$work/r8"
  expect model_one_rank 1 "model_$last.h5: no such model file (rank $last)"
  run_case case_one_rank --solver probe --model "$work/model.h5" --case "$work/case_RANK.ini" --output "$work/r9"
  expect case_one_rank 1 "case_$last.ini: cannot open the case file (rank $last)"
  printf '[run]\nstep-cont = 3\n' >"$work/case_bad_$last.ini"; cp "$work/case.ini" "$work/case_bad_0.ini"
  run_case case_bad_one_rank --solver probe --model "$work/model.h5" --case "$work/case_bad_RANK.ini" --output "$work/r10"
  expect case_bad_one_rank 2 "unknown key 'run.step-cont'"
  # rank 0 finds the plugin, the last rank looks in an empty folder only
  mkdir -p "$work/empty"
  ln -s "$PROBE_DIR" "$work/plugins_0"; ln -s "$work/empty" "$work/plugins_$last"
  saved=$PROBE_DIR
  PROBE_DIR="$work/plugins_RANK"
  CMDHUB_PLUGIN_PATH= run_case plugin_one_rank "${base[@]}" --output "$work/r11"
  PROBE_DIR=$saved
  expect plugin_one_rank 1 "no solver plugin named 'probe'"
fi
echo PASS
