#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, docs/fuzzing.md) with clang under ASan + UBSan in
# build/fuzz and runs each for SECONDS (default 30) on a copy of its seed corpus, so the
# committed corpus never grows. One line per target: runs, exec/s, coverage, corpus size,
# result. Exits non-zero when any target found a crash, leak, timeout or out-of-memory; the
# reproducer is kept as build/fuzz/crashes/<target>-<kind>-<hash>.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]     TARGET: ply, stl, ..., as fuzz/<TARGET>_fuzzer.cpp
#
# The build is -O1 with line tables and assertions on (no NDEBUG): assertion failures are findings.
# Environment: FUZZ_SEED (libFuzzer's -seed, default 1: the same mutations every run),
# FUZZ_BUILD_JOBS (default 1), FUZZ_SKIP_BUILD=1 (use the build as it is),
# CXX (default clang++), FUZZ_BUILD_DIR (default build/fuzz).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FUZZ_BUILD_DIR:-$repo/build/fuzz}"
seconds="${1:-30}"
[[ $# -gt 0 ]] && shift
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [[ "$seconds" -eq 0 ]]; then
  echo "fuzz.sh: SECONDS '$seconds' is not a positive whole number" >&2
  exit 2
fi

all_targets=()
for source in "$repo"/fuzz/*_fuzzer.cpp; do
  name="$(basename "$source" _fuzzer.cpp)"
  all_targets+=("$name")
done
targets=("$@")
[[ ${#targets[@]} -eq 0 ]] && targets=("${all_targets[@]}")
for target in "${targets[@]}"; do
  if [[ ! -f "$repo/fuzz/${target}_fuzzer.cpp" ]]; then
    echo "fuzz.sh: no target '$target'; expected one of ${all_targets[*]}" >&2
    exit 2
  fi
done

if [[ "${FUZZ_SKIP_BUILD:-0}" != 1 ]]; then
  cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
    -DCMAKE_CXX_COMPILER="${CXX:-clang++}" -DTOUCHTRACK_BUILD_FUZZ=ON -DTOUCHTRACK_SANITIZE=ON \
    -DTOUCHTRACK_BUILD_TESTS=OFF -DTOUCHTRACK_BUILD_BENCH=OFF >"$build.configure.log" 2>&1 ||
    { cat "$build.configure.log" >&2; exit 1; }
  fuzzer_targets=()
  for target in "${targets[@]}"; do fuzzer_targets+=("${target}_fuzzer"); done
  cmake --build "$build" --target "${fuzzer_targets[@]}" -j "${FUZZ_BUILD_JOBS:-1}"
fi

# UBSan findings abort (TOUCHTRACK_SANITIZE builds with -fno-sanitize-recover=undefined).
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-allocator_may_return_null=0:detect_stack_use_after_return=1}"

mkdir -p "$build/crashes"
failed=0
printf '%-14s %10s %8s %6s %7s  %s\n' target runs exec/s cov corpus result
for target in "${targets[@]}"; do
  binary="$build/fuzz/${target}_fuzzer"
  work="$build/run/$target"
  rm -rf "$work"
  mkdir -p "$work/corpus"
  if [[ -d "$repo/fuzz/corpus/$target" ]]; then cp -R "$repo/fuzz/corpus/$target/." "$work/corpus/"; fi
  options=(-seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048
           -print_final_stats=1 -artifact_prefix="$build/crashes/$target-")
  if [[ -f "$repo/fuzz/$target.dict" ]]; then options+=(-dict="$repo/fuzz/$target.dict"); fi
  log="$work/fuzz.log"
  status=0
  (cd "$work" && "$binary" "${options[@]}" corpus) >"$log" 2>&1 || status=$?

  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)"
  cov="$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | cut -d' ' -f2)"
  corpus="$(find "$work/corpus" -type f | wc -l)"
  if [[ $status -eq 0 ]]; then
    result=ok
  else
    failed=1
    artifact="$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)"
    kind="$(grep -m 1 -o 'ERROR: libFuzzer: [a-z -]*[a-z]\|ERROR: AddressSanitizer: [a-z-]*\|runtime error: .*' "$log" || true)"
    result="FAILED (exit $status${kind:+: $kind}) ${artifact:-no reproducer written}; log $log"
  fi
  printf '%-14s %10s %8s %6s %7s  %s\n' "$target" "${runs:-?}" "${rate:-?}" "${cov:-?}" "$corpus" "$result"
done
exit "$failed"
