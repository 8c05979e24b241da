#!/usr/bin/env bash
# srcampaign's throughput on threads, worker processes and MPI ranks, same campaign, same
# machine: the MPI overhead. bench/campaign_mpi.sh BUILD_DIR [CAMPAIGN] [REPEATS] [SAMPLES]
# (SAMPLES: the campaign's first SAMPLES samples; default all of them)
# Prints the median wall time of each configuration and samples/s.
set -euo pipefail
build=${1:-build}
campaign=${2:-tests/data/campaign/short_execute.yaml}
repeats=${3:-5}
app="$build/apps/srcampaign"
mpirun=$(command -v mpirun || true)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
samples=${4:-$(sed -n 's/^samples: *//p' "$campaign")}
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
measure() {  # label, command...
  local label=$1; shift
  local times=()
  for ((r = 0; r < repeats; ++r)); do
    rm -rf "$scratch/out"
    local start end
    start=$(date +%s.%N)
    "$@" "$campaign" --samples "$samples" --output "$scratch/out" --quiet
    end=$(date +%s.%N)
    times+=("$(echo "$end - $start" | bc)")
  done
  local m
  m=$(printf '%s\n' "${times[@]}" | median)
  printf '%-28s median %.3f s  %.2f samples/s\n' "$label" "$m" "$(echo "$samples / $m" | bc -l)"
}
measure "threads 1" "$app" --threads 1
measure "threads 2" "$app" --threads 2
measure "processes 2" "$app" --processes 2 --threads 1
if [ -n "$mpirun" ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  # OpenMPI binds each rank to one core by default (np <= 2): a rank's
  # threads would then share that core. Unbound, like the forked processes.
  measure "mpirun -np 1, threads 2" "$mpirun" -np 1 --oversubscribe --bind-to none "$app" --threads 2
  measure "mpirun -np 2, threads 1" "$mpirun" -np 2 --oversubscribe --bind-to none "$app" --threads 1
else
  echo "mpirun not found: no MPI figures"
fi
