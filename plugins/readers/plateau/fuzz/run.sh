#!/usr/bin/env bash
# Bounded libFuzzer run of the plateau parser (ctest label fuzz, tools/test).
#   plugins/readers/plateau/fuzz/run.sh [SECONDS] [WORKDIR]
# Seeds: the real tsunami file, one real building, three real triangles, and
# the building file's first 64 KiB (truncated).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../../.." && pwd)
secs=${1:-30}
work=${2:-$root/build/plateau-fuzz}
data=$here/../test/data
seeds=$work/seeds
mkdir -p "$seeds"
cp "$data/523855_tnm_6697_op.gml" "$seeds/"
head -c 65536 "$data/52397519_bldg_6697_op.gml" > "$seeds/bldg_head.gml"
# The header, the second building (lines 471-574), the closing tag.
{ sed -n '1,8p' "$data/52397519_bldg_6697_op.gml"; sed -n '471,574p' "$data/52397519_bldg_6697_op.gml"; echo '</core:CityModel>'; } \
  > "$seeds/bldg_one.gml"
{ sed -n '1,19p' "$data/523965_dem_6697_05_op.gml"; sed -n '20,40p' "$data/523965_dem_6697_05_op.gml";
  echo '</gml:trianglePatches></gml:TriangulatedSurface></dem:tin></dem:TINRelief></dem:reliefComponent></dem:ReliefFeature></core:cityObjectMember></core:CityModel>'; } \
  > "$seeds/dem_small.gml"
exec "$root/tools/fuzz/run-xml-fuzzer.sh" plateau "$secs" "$work" "$seeds" "$here/plateau_fuzz.cpp" "$here/../plateau_format.cpp"
