#!/usr/bin/env bash
# The paper's tsunami-on-a-city case, projected (issue 9 part 5; SPEC 9, 12):
#   1. a generated 800 x 600 m city at d0 = 1 m (physical-case make paper-city:
#      streets and box buildings 6 .. 40 m high on a 2.34 % slope, a water mass
#      over the first 300 m, 10 m deep at the sea end) as a CMD file;
#   2. cmdconvert --from cmd --to particles: conversion time, peak memory and
#      particle counts, next to the paper's 1,077,670 fluid and 1,670,434
#      boundary particles;
#   3. mpirun -np RANKS cmdsolve for STEPS steps of the paper's settings
#      (nu = 1e-6, dt = 0.00125 s, c0 = 200 m/s, h = 1.2 d0): the measured
#      cost per step and the projected time of the paper's 20,000 steps,
#      next to its 14.5 hours on 32 processors.
# Not a ctest (it takes minutes and about 1.5 GB). Figures: docs/paper-case.md.
#   bench/paper_case.sh [OUTPUT_DIR]          (default /tmp/cmdhub-paper-case)
# Environment: CMDHUB_BUILD (build folder, default ./build), RANKS (MPI ranks,
# default 2), STEPS (time steps, default 10), KEEP=1 keeps the model and run.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=$(realpath -m "${1:-/tmp/cmdhub-paper-case}")
build=$(realpath -m "${CMDHUB_BUILD:-$here/build}")
ranks=${RANKS:-2}
steps=${STEPS:-10}
bin=$build/bin
for t in physical-case cmdconvert cmdsolve; do
  [ -x "$bin/$t" ] || { echo "paper_case: $bin/$t is missing (build with cmake --build $build)" >&2; exit 1; }
done
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export CMDHUB_PLUGIN_PATH=${CMDHUB_PLUGIN_PATH:-$build/lib/cmdhub/plugins}
rm -rf "$out"
mkdir -p "$out"
step() { printf '\n== %s\n' "$*"; }

step "1. the city: 800 x 600 m at d0 = 1 m (CMD file)"
"$bin/physical-case" make paper-city --output "$out/paper-city.cmd.h5"
opts=$("$bin/physical-case" make paper-city --output "$out/paper-city.cmd.h5" --print-particle-options)

step "2. CMD -> particle city model: cmdconvert --from cmd --to particles $opts"
# shellcheck disable=SC2086
/usr/bin/time -f '%e %M' -o "$out/convert.time" \
  "$bin/cmdconvert" --from cmd --to particles --input "$out/paper-city.cmd.h5" --output "$out/city.h5" $opts \
  --report "$out/convert.json"

step "3. SPH: mpirun -np $ranks cmdsolve, $steps steps of the paper's settings"
cat >"$out/paper.ini" <<INI
# SPEC 12's tsunami on a city: nu = 1e-6, dt = 0.00125 s (c0 = 200 m/s gives
# 0.25 d0 / c0 = 0.00125 s at d0 = 1 m), h = 1.2 d0; 20,000 steps = 25 s.
[time]
end = 25
dt = 0.00125
max-steps = $steps
progress-every = 30
[fluid]
rho0 = 1000
nu = 1.0e-6
c0 = 200
[forces]
gravity = 0 0 -9.81
[domain]
open = x- x+ y- y+ z- z+
INI
start=$(date +%s.%N)
set +e
/usr/bin/time -f '%e %M %U %S' -o "$out/solve.time" \
  mpirun -np "$ranks" "$bin/cmdsolve" --solver sph --model "$out/city.h5" --case "$out/paper.ini" \
  --output "$out/run" 2>&1 | tee "$out/solve.log"
rc=${PIPESTATUS[0]}
set -e
if [ "$rc" -ne 0 ]; then
  echo "paper_case: cmdsolve on $ranks rank(s) failed (exit $rc); see $out/solve.log" >&2
  exit "$rc"
fi

step "figures"
python3 - "$out" "$ranks" <<'PY'
import json, os, platform, sys
out, ranks = sys.argv[1], int(sys.argv[2])
c = json.load(open(os.path.join(out, "convert.json")))
r = json.load(open(os.path.join(out, "run", "report.json")))
p, s = c["particles"], r["sph"]
ct_wall, ct_rss = open(os.path.join(out, "convert.time")).read().split()
st_wall, st_rss, st_user, st_sys = open(os.path.join(out, "solve.time")).read().split()
cpu_share = (float(st_user) + float(st_sys)) / float(st_wall) / ranks  # of the ranks' cores, whole run
steps = s["steps"]
per_step = 1.0 / s["steps_per_second"]
proj_h = 20000 * per_step / 3600
cpu = ""
try:
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
except OSError:
    pass
print(f"machine: {platform.node()}, {os.cpu_count()} cores ({cpu}), load average {os.getloadavg()[0]:.1f} at the end")
print(f"particles: {p['fluid']:,} fluid + {p['boundary']:,} boundary = {p['total']:,}   (paper: 1,077,670 fluid + 1,670,434 boundary = 2,748,104)")
print(f"conversion (cmdconvert --from cmd --to particles): {c['timings']['total_s']:.2f} s in the tool "
      f"(particles writer {p['seconds']:.2f} s, model {p['seconds_model']:.2f} s), {float(ct_wall):.2f} s whole process; "
      f"peak memory {p['peak_memory_bytes'] / 2**20:.0f} MiB (VmHWM), {int(ct_rss) / 1024:.0f} MiB max RSS")
print(f"solver: {ranks} rank(s), {steps} steps, {per_step:.2f} s per step ({s['fluid_particle_steps_per_second']:.3g} fluid particle-steps/s), "
      f"run {s['wall_seconds']:.1f} s incl. reading the model and 2 snapshots, whole mpirun {float(st_wall):.1f} s "
      f"(each rank got {100 * cpu_share:.0f} % of a core on average: a shared machine); "
      f"solver peak memory {float(s['peak_memory_bytes']) / 2**20:.0f} MiB per rank, {s['bytes_per_particle']:.0f} bytes/particle in its arrays")
print(f"projected 20,000 steps: {proj_h:.1f} h on {ranks} rank(s) = {proj_h * ranks:.0f} processor-hours   "
      f"(paper: 14.5 h on 32 processors = 464 processor-hours)")
PY
[ "${KEEP:-0}" = 1 ] || rm -rf "$out/city.h5" "$out/city.h5.xmf" "$out/run/snapshots" "$out/paper-city.cmd.h5"
