#!/usr/bin/env bash
# Builds a libFuzzer target of one of the XML (GML) readers with clang,
# ASan and UBSan, linked with libxml2 and the core's XmlStream, and runs it
# for a bounded time on a seed corpus. Used by plugins/readers/{fgd,plateau}/fuzz/run.sh.
#   tools/fuzz/run-xml-fuzzer.sh NAME SECONDS WORKDIR SEED_DIR SOURCE...
# The first SOURCE is the fuzz target (it defines LLVMFuzzerTestOneInput).
# Exit status non-zero when the fuzzer finds a crash, a leak or a sanitizer
# error; the reproducer is left in WORKDIR/artifacts.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
name=$1 secs=$2 work=$3 seeds=$4
shift 4
cxx=${CXX_FUZZ:-$(command -v clang++-14 || command -v clang++ || true)}
if [ -z "$cxx" ]; then
  echo "$name fuzz: clang++ not found (Debian: clang, libclang-rt-14-dev)" >&2
  exit 1
fi
mkdir -p "$work/corpus" "$work/artifacts"
cp -f "$seeds"/* "$work/corpus/"
bin=$work/${name}_fuzz
srcs=("$@" "$root/core/src/xml_stream.cpp" "$root/core/src/shape.cpp")
if [ ! -x "$bin" ] || [ -n "$(find "${srcs[@]}" "$root/core/include/cmdhub" "$(dirname "$1")/.." -name '*.hpp' -newer "$bin" 2>/dev/null)" ] \
   || [ -n "$(find "${srcs[@]}" -newer "$bin" 2>/dev/null)" ]; then
  echo "$name fuzz: building $bin with $cxx"
  # shellcheck disable=SC2046
  "$cxx" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -I"$root/core/include" -I"$(dirname "$1")/.." $(pkg-config --cflags libxml-2.0) "${srcs[@]}" \
    $(pkg-config --libs libxml-2.0) -o "$bin"
fi
echo "$name fuzz: running for ${secs} s"
cd "$work"
"$bin" -max_total_time="$secs" -max_len=100000 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" -print_final_stats=1 corpus 2>&1 | tail -n 25
