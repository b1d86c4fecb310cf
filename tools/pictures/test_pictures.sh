#!/usr/bin/env bash
# Tests of tools/pictures/make-pictures on a synthetic run folder
# (make_test_run.py: flat ground of boundary particles, one building, fluid
# blocks of known height). Run by ctest (test "pictures") or by hand:
#   tools/pictures/test_pictures.sh [WORKDIR]
# Needs /usr/bin/python3 with numpy, h5py, matplotlib, skimage (Debian
# python3-numpy python3-h5py python3-matplotlib python3-skimage). The 3D view
# is made with ParaView if pvbatch and xvfb-run work here, else matplotlib;
# either must give a PNG.
set -u
here=$(cd "$(dirname "$0")" && pwd)
work=${1:-$(mktemp -d /tmp/test_pictures.XXXXXX)}
[ $# -ge 1 ] || trap 'rm -rf "$work"' EXIT
rm -rf "$work" && mkdir -p "$work"
PY=/usr/bin/python3
MP=$here/make-pictures
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
pass() { echo "ok: $*"; }

$PY "$here/make_test_run.py" "$work/run" || { echo "FAIL: cannot make the synthetic run"; exit 1; }
"$MP" "$work/run" --output "$work/pics" >"$work/out.txt" 2>"$work/err.txt" || {
  cat "$work/out.txt" "$work/err.txt"; echo "FAIL: make-pictures exit $?"; exit 1; }
cat "$work/out.txt"

# 1. Every expected file, PNGs valid (signature, IHDR, decodable, nonzero size).
for f in depth_snap_000000.png depth_snap_000001.png view3d_snap_000000.png view3d_snap_000001.png \
         hazard_max_depth.png iso_snap_000000.vtk iso_snap_000001.vtk iso.vtk.series ground.vtk \
         depth_snap_000000.asc pictures.json; do
  [ -s "$work/pics/$f" ] || fail "missing or empty: $f"
done
$PY - "$work/pics" <<'EOF' && pass "PNGs are valid PNG images" || fail "PNG check"
import glob, struct, sys, zlib
import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg
pngs = sorted(glob.glob(sys.argv[1] + "/*.png"))
assert len(pngs) == 5, pngs
for p in pngs:
    b = open(p, "rb").read()
    assert b[:8] == b"\x89PNG\r\n\x1a\n", p + ": no PNG signature"
    assert b[12:16] == b"IHDR", p + ": no IHDR"
    w, h = struct.unpack(">II", b[16:24])
    assert w >= 300 and h >= 200, "%s: %d x %d" % (p, w, h)
    img = mpimg.imread(p)
    assert img.shape[0] == h and img.shape[1] == w, p
    # Not a blank picture: more than one colour.
    assert img.reshape(-1, img.shape[-1]).std(axis=0).max() > 0.01, p + ": one colour"
EOF

# 2. Depths. Expected from the construction (make_test_run.py): fluid layers at
# z = d0 .. n d0 over ground whose top layer is at z = 0: depth H = n d0,
# 3.0 m at t = 0 over columns x 5..14, y 8..19; 1.5 m at t = 0.5 over x 5..24.
# The interior (two columns in from the block's edge) must be within d0/2 = 0.25
# of H; outside the block dry.
$PY - "$work/pics" <<'EOF' && pass "depth = H within d0/2 inside the blocks, dry outside, volume 90 m^3" || fail "depth"
import sys
import numpy as np
d0 = 0.5
def read(p):
    lines = open(p).read().split("\n")
    head = dict((l.split()[0].lower(), float(l.split()[1])) for l in lines[:6])
    z = np.array(" ".join(lines[6:]).split(), dtype=float).reshape(int(head["nrows"]), int(head["ncols"]))[::-1]
    return head, np.where(z == -9999, np.nan, z)
for name, H, i1 in (("depth_snap_000000.asc", 3.0, 15), ("depth_snap_000001.asc", 1.5, 25)):
    head, z = read(sys.argv[1] + "/" + name)
    assert head["cellsize"] == d0 and head["xllcorner"] == 0 and head["yllcorner"] == 0, head
    assert z.shape == (30, 40), z.shape
    inner = z[8 + 2:20 - 2, 5 + 2:i1 - 2]
    assert np.all(np.abs(inner - H) <= d0 / 2), (name, np.nanmin(inner), np.nanmax(inner))
    block = np.zeros_like(z, dtype=bool)
    block[8:20, 5:i1] = True
    assert np.all(np.isnan(z[~block])), name + ": wet outside the block"
    assert np.all(np.isfinite(z[block])), name + ": dry inside the block"
    # The water's volume: 720 particles standing for d0^3 each = 90 m^3 in both.
    vol = np.nansum(z) * d0 * d0
    assert abs(vol - 720 * d0 ** 3) < 1e-6, (name, vol)
EOF

# 3. Iso-surfaces: the legacy VTK PolyData parses (counts of points and
# triangles as declared, indices in range), and its bounding box is the
# water volume's within d0: t = 0: x 2.5..7.5, y 4..10, z 0.25..3.25;
# t = 0.5: x 2.5..12.5, y 4..10, z 0.25..1.75.
$PY - "$work/pics" <<'EOF' && pass "iso-surfaces parse; bounding boxes match the blocks within d0" || fail "iso-surface"
import json, sys
import numpy as np
d0 = 0.5
def parse(p):
    t = open(p).read().split("\n")
    assert t[0].startswith("# vtk DataFile"), p
    assert t[2].strip() == "ASCII" and t[3].strip() == "DATASET POLYDATA", p
    k = 4
    kw, n, _ = t[k].split(); n = int(n); assert kw == "POINTS"
    pts = np.array(" ".join(t[k + 1:k + 1 + n]).split(), dtype=float).reshape(n, 3)
    k += 1 + n
    kw, m, size = t[k].split(); m, size = int(m), int(size); assert kw == "POLYGONS"
    polys = np.array(" ".join(t[k + 1:k + 1 + m]).split(), dtype=np.int64)
    assert polys.size == size, (polys.size, size)
    polys = polys.reshape(m, 4)
    assert np.all(polys[:, 0] == 3) and polys[:, 1:].min() >= 0 and polys[:, 1:].max() < n
    return pts, polys
cases = {"iso_snap_000000.vtk": [2.5, 4, 0.25, 7.5, 10, 3.25], "iso_snap_000001.vtk": [2.5, 4, 0.25, 12.5, 10, 1.75]}
for name, want in cases.items():
    pts, polys = parse(sys.argv[1] + "/" + name)
    assert len(pts) > 100 and len(polys) > 100, (name, len(pts), len(polys))
    got = np.r_[pts.min(axis=0), pts.max(axis=0)]
    assert np.all(np.abs(got - want) <= d0), (name, got, want)
    # Closed surface: every edge in exactly two triangles.
    e = np.sort(np.vstack([polys[:, [1, 2]], polys[:, [2, 3]], polys[:, [3, 1]]]), axis=1)
    _, c = np.unique(e, axis=0, return_counts=True)
    assert np.all(c == 2), name + ": not closed"
    print("  %s: %d points, %d triangles, box %s" % (name, len(pts), len(polys), np.round(got, 3)))
s = json.load(open(sys.argv[1] + "/iso.vtk.series"))
assert [f["time"] for f in s["files"]] == [0.0, 0.5], s
EOF

# 4. ParaView opens the iso-surface (if pvpython is here): same counts.
if command -v pvpython >/dev/null; then
  out=$(pvpython --force-offscreen-rendering - 2>/dev/null <<EOF
from paraview.simple import LegacyVTKReader, UpdatePipeline
r = LegacyVTKReader(FileNames=["$work/pics/iso_snap_000000.vtk"])
UpdatePipeline(proxy=r)
i = r.GetDataInformation()
print("PV", i.GetNumberOfPoints(), i.GetNumberOfCells())
from paraview.simple import OpenDataFile
s = OpenDataFile("$work/pics/iso.vtk.series")
print("SERIES", " ".join("%g" % t for t in s.TimestepValues))
EOF
)
  want=$(awk '/^POINTS/{p=$2} /^POLYGONS/{c=$2} END{print "PV", p, c}' "$work/pics/iso_snap_000000.vtk")
  [ "$(echo "$out" | grep '^PV')" = "$want" ] && pass "ParaView reads the iso-surface ($want)" || fail "ParaView read: '$out' vs '$want'"
  [ "$(echo "$out" | grep '^SERIES')" = "SERIES 0 0.5" ] && pass "ParaView opens iso.vtk.series with times 0, 0.5" \
    || fail "ParaView series: '$out'"
fi

# 5. --times picks the nearest snapshot; --3d none; only the asked-for pictures.
"$MP" "$work/run" --times 0.4 --3d none --output "$work/pics2" --quiet 2>"$work/err2.txt" || fail "--times 0.4: exit $?"
[ -s "$work/pics2/depth_snap_000001.png" ] && [ ! -e "$work/pics2/depth_snap_000000.png" ] && \
  [ ! -e "$work/pics2/view3d_snap_000001.png" ] && pass "--times 0.4 gives snapshot 1 only" || fail "--times 0.4"

# 6. Ground from --elevation (a flat grid at z = 0: the same solid surface as
# the particles' top layer) gives the same depths.
$PY - "$work/elev.asc" <<'EOF'
import sys
with open(sys.argv[1], "w") as f:
    f.write("ncols 40\nnrows 30\nxllcorner 0\nyllcorner 0\ncellsize 0.5\nNODATA_value -9999\n")
    for _ in range(30):
        f.write(" ".join(["0"] * 40) + "\n")
EOF
"$MP" "$work/run" --elevation "$work/elev.asc" --times 0 --3d none --output "$work/pics3" --quiet \
  && cmp -s "$work/pics3/depth_snap_000000.asc" "$work/pics/depth_snap_000000.asc" \
  && pass "--elevation gives the same depths" || fail "--elevation"

# The model (here the t = 0 state, as a model file holds it) as ground source: same depths at t = 0.5.
"$MP" "$work/run" --model "$work/run/snapshots/snap_000000.h5" --times 0.5 --3d none --output "$work/pics5" --quiet \
  && cmp -s "$work/pics5/depth_snap_000001.asc" "$work/pics/depth_snap_000001.asc" \
  && pass "--model gives the same depths" || fail "--model"

# 7. --buildings: the building's outline (columns 30..34 x 10..14 = x 15..17.5,
# y 5..7.5) from a GeoJSON FeatureCollection is drawn; the depths do not change.
cat >"$work/buildings.geojson" <<'EOF'
{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"building_id": 7},
 "geometry": {"type": "Polygon", "coordinates": [[[15, 5], [17.5, 5], [17.5, 7.5], [15, 7.5], [15, 5]]]}}]}
EOF
"$MP" "$work/run" --buildings "$work/buildings.geojson" --times 0 --3d none --output "$work/pics4" --quiet \
  && cmp -s "$work/pics4/depth_snap_000000.asc" "$work/pics/depth_snap_000000.asc" \
  && ! cmp -s "$work/pics4/depth_snap_000000.png" "$work/pics/depth_snap_000000.png" \
  && pass "--buildings draws outlines, same depths" || fail "--buildings"
echo '{"type": "Feature"}' >"$work/notfc.geojson"

# 7b. The solver's hazard files (make_test_run.py --hazard): the maps of
# hazard.cmd.h5 over its building footprints, the force plot of the most loaded
# buildings (building_forces.csv: building b peaks at 1000 b N, so 6, 5, 4, ...),
# the gauge plot.
$PY "$here/make_test_run.py" "$work/run_h" --hazard || fail "make_test_run.py --hazard"
"$MP" "$work/run_h" --3d none --top-buildings 3 --output "$work/pics_h" --quiet || fail "make-pictures on hazard files"
$PY - "$work/pics_h" <<'EOF' && pass "hazard maps from hazard.cmd.h5, force plot (6, 5, 4), gauge plot" || fail "hazard pictures"
import json, struct, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg
d = sys.argv[1]
j = json.load(open(d + "/pictures.json"))
got = {h["png"]: h["grid"] for h in j["hazard"]}
for n in ("max_depth", "max_speed", "arrival_time"):
    assert got.get("hazard_%s.png" % n) == "hazard.cmd.h5:/grids/" + n, got
assert j["most_loaded_buildings"] == [6, 5, 4], j["most_loaded_buildings"]
assert j["gauges"] == 2 and j["gauges_png"] == "gauges.png" and j["forces_png"] == "forces_top.png", j
for p in ["hazard_max_depth.png", "hazard_max_speed.png", "hazard_arrival_time.png", "forces_top.png", "gauges.png"]:
    b = open(d + "/" + p, "rb").read()
    assert b[:8] == b"\x89PNG\r\n\x1a\n", p
    img = mpimg.imread(d + "/" + p)
    assert img.shape[0] >= 200 and img.shape[1] >= 300, p
    assert img.reshape(-1, img.shape[-1]).std(axis=0).max() > 0.01, p + ": one colour"
EOF
printf 't,building_id,fx\n0,1,2\n' >"$work/run_h/building_forces.csv"

# 8. Bad input: one line 'make-pictures: error: ...' on stderr, exit 1.
bad() {  # name, expected text, args...
  local name=$1 text=$2; shift 2
  "$MP" "$@" >"$work/$name.out" 2>"$work/$name.err"
  local rc=$?
  if [ $rc -ne 1 ]; then fail "$name: exit $rc, expected 1"; return; fi
  if [ "$(wc -l <"$work/$name.err")" -ne 1 ]; then cat "$work/$name.err"; fail "$name: not one line"; return; fi
  grep -q '^make-pictures: error: ' "$work/$name.err" || { fail "$name: no prefix"; return; }
  grep -qF -- "$text" "$work/$name.err" || { cat "$work/$name.err"; fail "$name: lacks '$text'"; return; }
  pass "$name: $(cat "$work/$name.err")"
}
bad missing_folder "no such folder" "$work/nothere"
mkdir -p "$work/empty"
bad empty_folder "no snapshots" "$work/empty"
mkdir -p "$work/notsnap/snapshots" && echo "hello" >"$work/notsnap/snapshots/snap_000000.h5"
bad not_hdf5 "not an HDF5 file" "$work/notsnap"
mkdir -p "$work/other/snapshots" && $PY -c "import h5py; h5py.File('$work/other/snapshots/snap_000000.h5','w')['x']=[1]"
bad not_particles "not a cmdhub particle file" "$work/other"
bad bad_times "--times" "$work/run" --times soon
bad missing_model "nothere.h5: no such file" "$work/run" --model "$work/nothere.h5"
bad bad_geojson "not a GeoJSON FeatureCollection" "$work/run" --buildings "$work/notfc.geojson"
bad bad_option "unrecognized arguments" "$work/run" --colour red
bad bad_forces_csv "building_forces.csv: no column 'f_horizontal'" "$work/run_h" --3d none

# 9. A real run (when CMDSOLVE is set, as ctest does): the synthetic t = 0 state
# as the model, 30 steps of cmdsolve --solver sph, make-pictures on its output
# folder. Every snapshot gets its pictures; the first is the model, so its depth
# is H = 3.0 m within d0/2 in the block's interior and its iso-surface box the block's.
sph_plugin=${CMDHUB_PLUGIN_PATH:-}/libcmd_solver_sph.so
if [ -n "${CMDSOLVE:-}" ] && [ -x "$CMDSOLVE" ] && [ -f "$sph_plugin" ]; then
  cp "$work/run/snapshots/snap_000000.h5" "$work/model.h5"
  printf '[time]\nend = 0.1\nmax-steps = 30\noutput-every = 0.02\n[fluid]\nmax-speed = 8\n[domain]\nopen = x- x+ y- y+\n' \
    >"$work/case.ini"
  if "$CMDSOLVE" --solver sph --model "$work/model.h5" --case "$work/case.ini" --output "$work/solved" \
       >"$work/solve.out" 2>&1; then
    "$MP" "$work/solved" --times all --3d none --output "$work/pics_solved" --quiet || fail "make-pictures on a cmdsolve run"
    $PY - "$work/solved" "$work/pics_solved" <<'EOF' && pass "cmdsolve run: pictures of every snapshot, t = 0 depth 3.0 m" || fail "cmdsolve run"
import glob, json, sys
import numpy as np
run, pics = sys.argv[1], sys.argv[2]
j = json.load(open(pics + "/pictures.json"))
snaps = sorted(glob.glob(run + "/snapshots/snap_*.h5"))
assert len(j["snapshots"]) == len(snaps) >= 2, (len(j["snapshots"]), len(snaps))
for s in j["snapshots"]:
    for k in ("depth_png", "iso_vtk", "depth_asc"):
        assert k in s, (s, k)
first = j["snapshots"][0]
assert first["time"] == 0 and first["step"] == 0, first
lines = open(pics + "/" + first["depth_asc"]).read().split("\n")
z = np.array(" ".join(lines[6:]).split(), dtype=float).reshape(30, 40)[::-1]
inner = z[10:18, 7:13]
assert np.all(np.abs(inner - 3.0) <= 0.25), inner
want = [2.5, 4, 0.25, 7.5, 10, 3.25]
assert np.all(np.abs(np.array(first["iso_bounds"]) - want) <= 0.5), first["iso_bounds"]
report = json.load(open(run + "/report.json"))
assert abs(j["snapshots"][-1]["time"] - report["sph"]["time_end"]) < 1e-9, (j["snapshots"][-1]["time"], report["sph"])
EOF
  else
    tail -3 "$work/solve.out"; fail "cmdsolve on the synthetic model"
  fi
else
  echo "skip: the cmdsolve run check (needs CMDSOLVE and \$CMDHUB_PLUGIN_PATH/libcmd_solver_sph.so built)"
fi

if [ $fails -ne 0 ]; then echo "FAILED: $fails check(s)"; exit 1; fi
echo "PASS"
