#!/usr/bin/env bash
# The short libFuzzer pass (docs/RELIABILITY.md): builds every fuzz target with clang,
# libFuzzer, ASan and UBSan in a separate configure, then fuzzes each for a few seconds from its
# committed seed corpus. New inputs go to a scratch corpus under the build directory, never
# into the source tree; crash reproducers land in <build>/artifacts/<target>/.
#
#   tests/fuzz/short_fuzz.sh [SOURCE_DIR [BUILD_DIR [SECONDS_PER_TARGET]]]
#
# Exit 0: no crash, leak or timeout. Exit 77 (ctest: skipped): no clang++ with libFuzzer here.
set -euo pipefail

source_dir=$(cd "${1:-$(dirname "$0")/../..}" && pwd)
build_dir=${2:-$source_dir/build/fuzz-libfuzzer}
seconds=${3:-8}
jobs=${MITE_FUZZ_BUILD_JOBS:-2}
# Bugs already reported and kept failing by the fuzz_open_* tests must not fail every pass;
# MITE_FUZZ_SKIP_KNOWN=0 finds them again.
if [ "${MITE_FUZZ_SKIP_KNOWN:-1}" = 1 ]; then export MITE_FUZZ_SKIP_KNOWN=1; else unset MITE_FUZZ_SKIP_KNOWN; fi

if ! command -v clang++ >/dev/null; then
  echo "short_fuzz: no clang++ (apt-get install clang libclang-rt-14-dev): skipped"
  exit 77
fi
probe_dir=$(mktemp -d)
trap 'rm -rf "$probe_dir"' EXIT
printf 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }\n' >"$probe_dir/probe.cpp"
if ! clang++ -fsanitize=fuzzer "$probe_dir/probe.cpp" -o "$probe_dir/probe" 2>/dev/null; then
  echo "short_fuzz: clang++ cannot link -fsanitize=fuzzer (libclang-rt-14-dev missing?): skipped"
  exit 77
fi

started=$(date +%s)
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  # -O1 -g1 as in the asan preset: about half the compile time of -O2 -g, and symbolised reports.
  cmake -S "$source_dir" -B "$build_dir" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" \
    -DMITE_FUZZ_LIBFUZZER=ON -DMITE_BUILD_BENCH=OFF -DMITE_SKIP_DIRS=locomote >"$build_dir.configure.log" 2>&1 ||
    { cat "$build_dir.configure.log"; exit 1; }
fi
cmake --build "$build_dir" --target mite_fuzz_targets -j "$jobs" >"$build_dir/short_fuzz_build.log" 2>&1 ||
  { tail -50 "$build_dir/short_fuzz_build.log"; exit 1; }
built=$(date +%s)
echo "short_fuzz: built the fuzz targets in $((built - started)) s"

failed=()
for target in "$build_dir"/tests/fuzz/fuzz_*; do
  [ -x "$target" ] || continue
  name=$(basename "$target")
  name=${name#fuzz_}
  scratch="$build_dir/short_fuzz_corpus/$name"
  artifacts="$build_dir/artifacts/$name/"
  mkdir -p "$scratch" "$artifacts"
  log="$build_dir/short_fuzz_$name.log"
  if "$target" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
       -artifact_prefix="$artifacts" "$scratch" "$source_dir/tests/fuzz/$name/corpus" >"$log" 2>&1; then
    echo "short_fuzz: $name: $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$') runs," \
         "$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1), no crash"
  else
    echo "short_fuzz: $name: FAILED (log $log, reproducers in $artifacts)"
    grep -E 'ERROR|SUMMARY|property violated|terminate called|what\(\)' "$log" | head -5 || true
    failed+=("$name")
  fi
done
echo "short_fuzz: fuzzed for $(($(date +%s) - built)) s, total $(($(date +%s) - started)) s"
if [ ${#failed[@]} -gt 0 ]; then
  echo "short_fuzz: failures in: ${failed[*]}"
  exit 1
fi
