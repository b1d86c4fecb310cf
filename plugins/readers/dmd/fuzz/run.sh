#!/usr/bin/env bash
# Builds the DM parser's libFuzzer target with clang and runs it for a
# bounded time on a seed corpus of the real DM excerpts.
#   plugins/readers/dmd/fuzz/run.sh [SECONDS] [WORKDIR]
# SECONDS defaults to 30; WORKDIR (build output, the growing corpus, crash
# files) defaults to build/dmd-fuzz. Exit status non-zero when the fuzzer
# finds a crash, a leak or a sanitizer error (the reproducer is left in WORKDIR).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../../.." && pwd)
secs=${1:-30}
work=${2:-$root/build/dmd-fuzz}
cxx=${CXX_FUZZ:-$(command -v clang++-14 || command -v clang++ || true)}
if [ -z "$cxx" ]; then
  echo "dmd fuzz: clang++ not found (Debian: clang, libclang-rt-14-dev)" >&2
  exit 1
fi
mkdir -p "$work/corpus" "$work/artifacts"
# Seeds: the real excerpts, and header-prefixed slices, cut to at most 64 KiB.
for f in "$here"/../test/data/*.dm.part; do
  head -c 65536 "$f" > "$work/corpus/seed_$(basename "$f")"
done
head -n 9 "$here/../test/data/02JF613_head.dm.part" > "$work/hdr"
cat "$work/hdr" "$here/../test/data/02JF613_layer7300_slice.dm.part" > "$work/corpus/seed_613_7300.dm"
cat "$work/hdr" "$here/../test/data/02JF613_contours7102_slice.dm.part" > "$work/corpus/seed_613_7102.dm"
rm -f "$work/hdr"
bin=$work/dm_fuzz
srcs=("$here/dm_fuzz.cpp" "$here/../dm_format.cpp" "$here/../dm_dataset.cpp" "$root/core/src/shape.cpp")
if [ ! -x "$bin" ] || [ -n "$(find "${srcs[@]}" "$here"/../*.hpp -newer "$bin" 2>/dev/null)" ]; then
  echo "dmd fuzz: building $bin with $cxx"
  "$cxx" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -I"$root/core/include" -I"$here/.." "${srcs[@]}" -o "$bin"
fi
echo "dmd fuzz: running for ${secs} s"
cd "$work"
"$bin" -max_total_time="$secs" -max_len=200000 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" -print_final_stats=1 corpus 2>&1 | tail -n 25
