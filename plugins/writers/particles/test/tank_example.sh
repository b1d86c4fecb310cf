#!/usr/bin/env bash
# The README's worked example, a laboratory tank from a hand-written CMD file,
# run as a user runs it (ctest particles_tank_example; needs CMDCONVERT,
# CMDSOLVE, MPIEXEC and CMDHUB_PLUGIN_PATH in the environment):
#   doc/tank_cmd.py -> cmdconvert --from cmd --to particles -> mpirun cmdsolve (5 steps)
# and checks the lines the README tells the user to check (on the simple
# cubic lattice, whose figures the README works out; the bcc default has its
# own tests, test_particles_bcc.cpp).
#   tank_example.sh WORKDIR
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
work=$1
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
for v in MPIEXEC CMDSOLVE CMDCONVERT; do
  [ -n "${!v:-}" ] || fail "$v is not set"
done
cd "$work" || fail "cd $work"
/usr/bin/python3 "$here/doc/tank_cmd.py" tank.cmd.h5 || fail "tank_cmd.py"
"$CMDCONVERT" --from cmd --to particles --input tank.cmd.h5 --output tank.h5 \
    --particles.fluid-box=0,0,1.228,1,0.55 --particles.walls="x- x+ y- y+" --particles.wall-top 1 \
    --particles.lattice sc --report tank.json >convert.out || { cat convert.out; fail "cmdconvert exit"; }
cat convert.out
expect() { grep -qF -- "$1" convert.out || fail "cmdconvert did not print: $1"; }
expect "particles: 61,588 boundary + 82,350 fluid = 143,938 particles (d0 0.020 m, n0 2, 165 x 54 columns)"
expect "particles: walls outside the extent, 2 columns (0.040 m) thick, top at z = 1.000 m: x- x -0.040 .. 0.000, x+ x 3.220 .. 3.260, y- y -0.040 .. 0.000, y+ y 1.000 .. 1.040 m (inner faces on the extent's edges)"
expect "particles: rounded to whole columns of d0 = 0.0200 m: fluid 1 box x 0.000 .. 1.228 -> 0.000 .. 1.220 m"
expect "particles: fluid 1 (fluid-box 0,0,1.228,1,0.55): water surface 0.550 m over 3,050 columns (1.220 m2); depth asked 0.550 m, made 0.540 m (27 layers); volume asked 0.6710 m3, made 0.6588 m3 (-1.82 %); largest depth difference -0.010 m"
cp "$here/doc/tank.ini" "$here/doc/tank_gauges.csv" . || fail "copy the case"
"$MPIEXEC" -np 1 --oversubscribe "$CMDSOLVE" --solver sph --model tank.h5 --case tank.ini --output run \
    --sph.time.max-steps 5 >solve.out || { cat solve.out; fail "cmdsolve exit"; }
tail -3 solve.out
# At t = 0 the gauge in the column reads the water surface asked over the
# floor (the solver's kernel surface, docs/hazard.md: within 1 mm, d0 / 20).
awk -F, '$1 == 0 && $3 == "column" { found = 1; d = $6 - 0.55; ok = d < 0.001 && d > -0.001 } END { exit !(found && ok) }' run/gauges.csv ||
  { cat run/gauges.csv; fail "the column's gauge does not read 0.55 m at t = 0"; }
echo "PASS"
