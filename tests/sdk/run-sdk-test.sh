#!/usr/bin/env bash
# Installs cmdhub into a temporary prefix, builds a plugin out of tree against
# that SDK (find_package(cmdhub)), and converts through it with the installed
# cmdconvert, without rebuilding cmdhub.
#   run-sdk-test.sh BUILD_DIR PLUGIN_SOURCE_DIR
set -euo pipefail
build=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
cmake -S "$src" -B "$tmp/plugin" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >"$tmp/configure.log" \
  || { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/plugin" >"$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }
ls "$tmp/plugin/libcmd_reader_xyz.so"
printf '# x y z\n100 200 1.5\n110 200 2.5\n120 210 3.5\n' >"$tmp/points.xyz"
env -u CMDHUB_PLUGIN_PATH "$tmp/prefix/bin/cmdconvert" --plugin-path "$tmp/plugin" --list-plugins | grep -E '^reader +xyz '
env -u CMDHUB_PLUGIN_PATH "$tmp/prefix/bin/cmdconvert" --plugin-path "$tmp/plugin" \
  --from xyz --to geojson --input "$tmp/points.xyz" --output "$tmp/out" --xyz.epsg 6670
ogrinfo -ro -so -al "$tmp/out/elevation_points.geojson" | tee "$tmp/ogr.txt"
grep -q "Feature Count: 3" "$tmp/ogr.txt"
grep -q "Japan Plane Rectangular CS II" "$tmp/ogr.txt"
echo "SDK out-of-tree plugin: OK"
