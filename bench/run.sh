#!/usr/bin/env bash
# Runs every benchmark executable of the build, repeated so that medians are
# quoted (this machine is noisy): `make bench`, or bench/run.sh BUILD_DIR.
set -euo pipefail
build=${1:-build}
shopt -s nullglob
benches=("$build"/bench/bench_*)
[ ${#benches[@]} -gt 0 ] || { echo "no benchmarks built in $build/bench" >&2; exit 1; }
for b in "${benches[@]}"; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b")"
  "$b" --benchmark_repetitions=${SRW_BENCH_REPETITIONS:-7} --benchmark_report_aggregates_only=true \
       --benchmark_display_aggregates_only=true --benchmark_min_time=${SRW_BENCH_MIN_TIME:-0.2}
done
