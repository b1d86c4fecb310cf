#!/usr/bin/env bash
# Reruns every SPH validation figure: makes each model, runs it with
# cmdsolve, compares it with its reference, and plots it.
#   tools/sph-validation/run_validation.sh BUILD_DIR OUT_DIR [quick]
# `quick` runs the channels to t = 40 s and skips d0 = 0.5 m.
# Takes about 15 minutes on one free core (the d0 = 0.5 m channels most of it).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "$1" && pwd)
out=$(mkdir -p "$2" && cd "$2" && pwd)
quick=${3:-}
model=$build/bin/sph-validation-model
solve() { mpirun -np 1 --oversubscribe "$build/bin/cmdsolve" --plugin-path "$build/lib/cmdhub/plugins" --solver sph "$@"; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

for case in couette poiseuille; do
  for d0 in 1 0.5; do
    [ -n "$quick" ] && [ "$d0" = 0.5 ] && continue
    dt=0.0125; [ "$d0" = 0.5 ] && dt=0.00625
    end=300; [ -n "$quick" ] && end=40
    run=$out/${case}_d0_$d0
    "$model" make $case --d0 $d0 --output "$run/model.h5"
    solve --model "$run/model.h5" --case "$here/cases/$case.ini" --output "$run" \
          --sph.time.dt $dt --sph.time.end $end
    "$model" compare $case "$run" --csv "$out/${case}_d0_$d0.csv" | tee "$out/${case}_d0_$d0.txt"
  done
done

"$model" make tank --d0 0.05 --output "$out/tank/model.h5"
solve --model "$out/tank/model.h5" --case "$here/cases/tank.ini" --output "$out/tank"
"$model" compare tank "$out/tank" --csv "$out/tank.csv" | tee "$out/tank.txt"

"$model" make dambreak --per-a 20 --output "$out/dambreak/model.h5"
solve --model "$out/dambreak/model.h5" --case "$here/cases/dambreak.ini" --output "$out/dambreak"
"$model" compare dambreak "$out/dambreak" --csv "$out/dambreak.csv" | tee "$out/dambreak.txt"

/usr/bin/python3 "$here/plot_validation.py" "$out" "$out/figures"
echo "figures in $out/figures"
