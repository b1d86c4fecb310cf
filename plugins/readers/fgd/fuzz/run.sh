#!/usr/bin/env bash
# Bounded libFuzzer run of the fgd parser (ctest label fuzz, tools/test).
#   plugins/readers/fgd/fuzz/run.sh [SECONDS] [WORKDIR]
# Seeds: the real BldA samples, a 10 x 5 DEM cut from the real tile, and the
# tile's first 64 KiB (truncated).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../../.." && pwd)
secs=${1:-30}
work=${2:-$root/build/fgd-fuzz}
data=$here/../test/data
seeds=$work/seeds
mkdir -p "$seeds"
cp "$data"/BldA*.xml "$seeds/"
dem=$data/FG-GML-5238-74-00-DEM5A-20161001.xml
head -c 65536 "$dem" > "$seeds/dem_head.xml"
awk 'BEGIN{t=0} /<gml:tupleList>/{print; t=1; n=0; next} /<\/gml:tupleList>/{t=0} t==1{ if (n<50) print; n++; next} {sub(/<gml:high>224 149</,"<gml:high>9 4<"); print}' \
  "$dem" > "$seeds/dem_small.xml"
exec "$root/tools/fuzz/run-xml-fuzzer.sh" fgd "$secs" "$work" "$seeds" "$here/fgd_fuzz.cpp" "$here/../fgd_format.cpp"
