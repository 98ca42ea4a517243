#!/usr/bin/env bash
# One simulation over MPI ranks against OpenMP threads (docs/mpi.md, issue 32 item 5): for the
# bonded sheet (200 x 200), the 1 M particle sheet (1000 x 1000) and the cone workload (the
# shortened HSVA case from its mid-breaking state), `icedem bench` as 1 rank x 1 thread, 1 rank
# x 2 threads and 2 ranks x 1 thread, REPS times each in turn (so that the three see one machine
# state), then the traffic (bytes and messages a rank sends per step) on 2, 4 and 8 ranks
# (oversubscribed: the bytes do not depend on the timing). One JSON line per run on stdout.
# usage: bash bench/mpi_scaling.sh ICEDEM CONE_STATE [REPS]
set -eu
icedem=$1 state=$2 reps=${3:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mpirun=(mpirun --oversubscribe --bind-to none)
tag() { python3 -c "import json,sys; j=json.load(sys.stdin); j['label']=sys.argv[1]; print(json.dumps(j))" "$1"; }
# name|workload|timed and warm-up steps
workloads=(
  "sheet-200x200|--nx 200 --ny 200|--steps 1000"
  "sheet-1000x1000|--nx 1000 --ny 1000|--steps 50 --warmup 5"
  "cone|--workload cone --state $state|--steps 500"
)
# make the cone's state once (minutes), outside the timings
"$icedem" bench --workload cone --state "$state" --steps 1 --threads 2 > /dev/null
for w in "${workloads[@]}"; do
  IFS='|' read -r name base steps <<< "$w"
  args="$base $steps"
  for r in $(seq "$reps"); do
    # shellcheck disable=SC2086
    "$icedem" bench $args --threads 1 | tag "$name 1 rank x 1 thread (rep $r)"
    # shellcheck disable=SC2086
    "$icedem" bench $args --threads 2 | tag "$name 1 rank x 2 threads (rep $r)"
    # shellcheck disable=SC2086
    "${mpirun[@]}" -np 2 "$icedem" bench $args --threads 1 | tag "$name 2 ranks x 1 thread (rep $r)"
  done
  for n in 4 8; do
    # shellcheck disable=SC2086
    "${mpirun[@]}" -np $n "$icedem" bench $base --threads 1 --steps 20 --warmup 2 |
      tag "$name $n ranks x 1 thread (traffic only: oversubscribed)"
  done
done
