#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each on a corpus seeded from data/ and
# tests/data/ (the valid files and the hand-made bad ones). A crash, a
# sanitizer finding, a leak, an exception other than InputError or
# std::invalid_argument, a 10 s input or 2 GB of memory fails the run; the
# reproducer is left in BUILD/fuzz-artifacts/. The mutation sequence is seeded
# (FUZZ_SEED, default 1) so a run repeats; another seed explores elsewhere.
#   fuzz/run.sh BUILD SECONDS [TARGET...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$1"
seconds="$2"
shift 2
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(robot state target capture_target trajectory scenario gains tuning)

seeds() {
  case "$1" in
    robot) ls "$root"/data/robots/*.yaml; find "$root"/tests/data/robots -name '*.yaml' ;;
    state) ls "$root"/data/states/*.yaml; find "$root"/tests/data/states -name '*.yaml' ;;
    target | capture_target)
      ls "$root"/data/targets/*.yaml "$root"/tests/data/collision/target*.yaml "$root"/tests/data/planning/*.yaml ;;
    trajectory) find "$root"/data "$root"/tests/data -name '*.csv' ;;
    scenario) ls "$root"/data/scenarios/*.yaml "$root"/tests/data/control/*.yaml ;;
    gains) grep -rl 'srw-gains' "$root"/data "$root"/tests/data ;;
    tuning) ls "$root"/data/tuning/*.yaml ;;
  esac
}

mkdir -p "$build/fuzz-artifacts"
status=0
for target in "${targets[@]}"; do
  corpus="$build/fuzz-corpus/$target"
  mkdir -p "$corpus"
  for seed in $(seeds "$target"); do cp -n "$seed" "$corpus/seed_$(basename "$seed")" 2>/dev/null || true; done
  log="$build/fuzz-artifacts/$target.log"
  echo "fuzz: $target for ${seconds} s ($(ls "$corpus" | wc -l) corpus files)"
  if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$build/fuzz/fuzz_$target" "$corpus" -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$build/fuzz-artifacts/$target-" -print_final_stats=1 > "$log" 2>&1; then
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$log" | sed "s/^/fuzz: $target: /"
  else
    echo "fuzz: $target FAILED (log: $log)"
    tail -40 "$log"
    status=1
  fi
done
exit $status
