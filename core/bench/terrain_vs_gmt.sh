#!/usr/bin/env bash
# Runs our gridders and GMT's surface side by side on the same samples of the
# synthetic sheet of terrain_figures (2 km x 1.5 km, 2 m contours, 5 m grid)
# and prints RMS / max error against the analytic terrain, inside the hull of
# the samples and over the whole sheet, with the time each took.
#   core/bench/terrain_vs_gmt.sh BUILD_DIR
# Needs `gmt` (Debian package gmt) for the GMT rows; without it prints ours only.
set -euo pipefail
build=$(cd "${1:?usage: terrain_vs_gmt.sh BUILD_DIR}" && pwd)  # absolute: the GMT part runs in a temporary folder
fig=$build/bin/terrain_figures
[ -x "$fig" ] || fig=$build/core/bench/terrain_figures
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$fig" --samples "$work/samples.xyz"
if ! command -v gmt >/dev/null; then
  echo "gmt not found: GMT rows skipped (apt-get install gmt)"
  exit 0
fi
echo "GMT $(gmt --version) surface on the same samples (pixel registration = our cell centres):"
cd "$work"  # gmt leaves gmt.history in the current folder
for t in 0 b0.5 b1 0.25 0.35; do
  # wall and cpu (user + sys) of the whole gmt process, reading and writing included
  /usr/bin/time -f "%e %U %S" -o "$work/time" \
    gmt surface "$work/samples.xyz" -R0/2000/0/1500 -I5 -r -T$t -G"$work/g.nc" 2>/dev/null
  read -r wall user sys < "$work/time"
  gmt grd2xyz "$work/g.nc" > "$work/g.xyz"
  line=$("$fig" --score "gmt surface -T$t" "$work/g.xyz" | tail -1)
  printf '%s  %s s wall %.2f s cpu\n' "$line" "$wall" "$(echo "$user + $sys" | bc)"
done
