#!/usr/bin/env bash
# Installs cmdhub into a temporary prefix, builds a plugin out of tree against
# that SDK (find_package(cmdhub)), and converts through it with the installed
# cmdconvert, without rebuilding cmdhub.
# The plugin links cmdhub::core only, so it must build without MPI, HDF5 or
# Eigen headers (issue 15): its compile lines must name none of them, and each
# installed header but the parallel ones must compile on its own without them.
# A second project asks for the parallel_io component and writes a particle
# file collectively.
#   run-sdk-test.sh BUILD_DIR PLUGIN_SOURCE_DIR [PARALLEL_IO_USER_SOURCE_DIR]
set -euo pipefail
build=$1 src=$2 pio=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
cmake -S "$src" -B "$tmp/plugin" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$tmp/configure.log" || { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/plugin" >"$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }
ls "$tmp/plugin/libcmd_reader_xyz.so"
if grep -Ei 'mpi|hdf5|eigen' "$tmp/plugin/compile_commands.json"; then
  echo "FAIL: the plugin's compile line names MPI, HDF5 or Eigen (above): cmdhub::core passes them on"; exit 1
fi
# (one translation unit with them all: as fast as one header)
for h in "$tmp/prefix/include/cmdhub/"*.hpp "$tmp/prefix/include/cmdhub/"*/*.hpp; do
  case "$(basename "$h")" in h5.hpp|parallel_io.hpp) continue ;; esac
  echo "#include \"$h\""
done >"$tmp/all_headers.cpp"
${CXX:-c++} -std=c++20 -fsyntax-only -I"$tmp/prefix/include" "$tmp/all_headers.cpp" \
  || { echo "FAIL: the installed headers (but h5.hpp, parallel_io.hpp) need more than Boost, nlohmann_json and the standard library"; exit 1; }
printf '# x y z\n100 200 1.5\n110 200 2.5\n120 210 3.5\n' >"$tmp/points.xyz"
env -u CMDHUB_PLUGIN_PATH "$tmp/prefix/bin/cmdconvert" --plugin-path "$tmp/plugin" --list-plugins | grep -E '^reader +xyz '
env -u CMDHUB_PLUGIN_PATH "$tmp/prefix/bin/cmdconvert" --plugin-path "$tmp/plugin" \
  --from xyz --to geojson --input "$tmp/points.xyz" --output "$tmp/out" --xyz.epsg 6670
ogrinfo -ro -so -al "$tmp/out/elevation_points.geojson" | tee "$tmp/ogr.txt"
grep -q "Feature Count: 3" "$tmp/ogr.txt"
grep -q "Japan Plane Rectangular CS II" "$tmp/ogr.txt"
if [ -n "$pio" ]; then
  cmake -S "$pio" -B "$tmp/pio" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >"$tmp/pio-configure.log" \
    || { cat "$tmp/pio-configure.log"; exit 1; }
  cmake --build "$tmp/pio" >"$tmp/pio-build.log" || { cat "$tmp/pio-build.log"; exit 1; }
  [ "$("$tmp/pio/parallel_io_user" "$tmp/two.h5")" = 2 ] || { echo "FAIL: parallel_io_user"; exit 1; }
  h5dump -H "$tmp/two.h5" | grep -q 'DATASET "position"' || { echo "FAIL: no particle file"; exit 1; }
  [ -f "$tmp/two.h5.xmf" ] || { echo "FAIL: no sidecar"; exit 1; }
fi
echo "SDK out-of-tree plugin: OK"
