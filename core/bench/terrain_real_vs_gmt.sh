#!/usr/bin/env bash
# Issue 21: the default gridder (tension T 0.35 at the edges) on the real DM
# excerpt 02JF711 (records 1-6878: 337 index contours with z in the north half
# of the 2 x 1.5 km sheet), on the reader's default 5 m grid (400 x 300 cells),
# with its seconds and CG iterations per level, beside GMT's blockmean +
# surface -Tb0.35 on the same samples and cells; then every 3rd contour hidden
# and both grids scored at its vertices (real relief, truth from the sheet).
#   core/bench/terrain_real_vs_gmt.sh BUILD_DIR [DM_FILE]
# Needs `gmt` (tools/setup --bench) for the GMT rows; without it prints ours only.
set -euo pipefail
build=$(cd "${1:?usage: terrain_real_vs_gmt.sh BUILD_DIR [DM_FILE]}" && pwd)
here=$(cd "$(dirname "$0")/../.." && pwd)
dm=${2:-$here/../shared/data/dm/02JF711_records1-6878.dm.part}
[ -f "$dm" ] || dm=/work/shared/data/dm/02JF711_records1-6878.dm.part
real=$build/bin/terrain_real
[ -x "$real" ] || real=$build/core/bench/terrain_real
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
# The reader maps the sheet; `nearest` makes the grid cells quickly (the bench grids them again).
"$build/bin/cmdconvert" -q --from dmd --to cmd --input "$dm" --output "$work/sheet.h5" --dmd.grid-method nearest
"$real" "$work/sheet.h5" --samples "$work/samples.xyz" --grid "$work/ours.xyz"
if ! command -v gmt >/dev/null; then
  echo "gmt not found: GMT rows skipped (tools/setup --bench)"
  exit 0
fi
# The cells: the sheet's extent at 5 m, pixel registration (= our cell centres).
read -r x0 y0 x1 y1 < <(awk 'NR==1{a=$1;b=$2;c=$1;d=$2} {if($1<a)a=$1;if($1>c)c=$1;if($2<b)b=$2;if($2>d)d=$2} END{print a-2.5,b-2.5,c+2.5,d+2.5}' "$work/ours.xyz")
R=-R$x0/$x1/$y0/$y1
cd "$work"  # gmt leaves gmt.history in the current folder
gridgmt() {  # samples.xyz -> gmt.xyz, prints wall and cpu of the two gmt processes
  /usr/bin/time -f "%e %U %S" -o "$work/time" sh -c \
    "gmt blockmean $1 $R -I5 -r > bm.xyz && gmt surface bm.xyz $R -I5 -r -Tb0.35 -Gg.nc 2>/dev/null"
  gmt grd2xyz g.nc > "$2"
  read -r wall user sys < "$work/time"
  printf 'GMT %s blockmean + surface -Tb0.35: %s s wall, %.2f s cpu\n' "$(gmt --version)" "$wall" "$(echo "$user + $sys" | bc)"
}
gridgmt "$work/samples.xyz" "$work/gmt.xyz"
"$real" "$work/sheet.h5" --compare "$work/gmt.xyz" | tail -1
echo "every 3rd contour hidden:"
"$real" "$work/sheet.h5" --holdout 3 --samples "$work/kept.xyz" | grep -E "^ours"
gridgmt "$work/kept.xyz" "$work/gmt_kept.xyz"
"$real" "$work/sheet.h5" --holdout 3 --compare "$work/gmt_kept.xyz" | grep "held-out" | tail -1
