#!/usr/bin/env bash
# Times `icedem bench` and the peer DEM codes on the same bonded-sheet workload in one run, so
# that the ratios come from the same machine state. Prints PEER lines (the peers' format) and a
# summary table. Usage: bash bench/compare_peers.sh PEERS_DIR [REPS]
#   PEERS_DIR: the folder with the peers' run_all.sh (shared/peers beside the checkout)
set -euo pipefail
cd "$(dirname "$0")/.."
peers=${1:?usage: compare_peers.sh PEERS_DIR [REPS]}
reps=${2:-1}
icedem=build/release/icedem
[ -x "$icedem" ] || { cmake --preset release >/dev/null && cmake --build --preset release; }
echo "# $(date -u +%FT%TZ)  nproc $(nproc)  cpu: $(lscpu | sed -n 's/^Model name: *//p')"
echo "# icedem $($icedem --version)"
for rep in $(seq "$reps"); do
  for size in "100 2000" "200 1000"; do
    set -- $size
    for threads in 1 2; do
      $icedem bench --nx "$1" --ny "$1" --steps "$2" --threads "$threads" |
        python3 -c 'import json,sys; d=json.load(sys.stdin); print("PEER icedem bonded_sheet %d %d %d %.3f %.3e" % (d["threads"], d["particles"], d["steps"], d["seconds"], d["particle_steps_per_s"]))'
    done
  done
done
REPS=$reps bash "$peers/run_all.sh"
