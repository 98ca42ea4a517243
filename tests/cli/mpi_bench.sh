#!/usr/bin/env bash
# `mpirun -np N icedem bench`: one simulation cut into slabs over N ranks (domain decomposition,
# engine/decomposition.hpp) ends in one process's state, bit for bit (state_hash), for 2-4 ranks
# (oversubscribed; -np 1 is a plain run) and 1 or 2 threads a rank: the bonded sheet, and the shortened HSVA case in
# breaking (water, the pieces' plate added mass, the cone), with bonds breaking while timed.
# usage: mpi_bench.sh ICEDEM MPIEXEC WORKDIR
set -u
icedem=$1 mpiexec=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
# shellcheck source=mpi_env.sh
source "$(dirname "$0")/mpi_env.sh"
mpirun=("$mpiexec" --oversubscribe)
field() { python3 -c "import json,sys; print(json.load(sys.stdin)[sys.argv[1]])" "$1"; }

sheet=(bench --nx 40 --ny 30 --steps 300 --warmup 0)
want=$("$icedem" "${sheet[@]}" --threads 1 | field state_hash) || fail "one process"
for n in 1 2 3 4; do
  for t in 1 2; do
    out=$("${mpirun[@]}" -np $n "$icedem" "${sheet[@]}" --threads $t) || fail "$n ranks: $out"
    got=$(printf '%s' "$out" | field state_hash)
    [ "$got" = "$want" ] || fail "bonded sheet over $n ranks x $t threads: $got, one process $want"
  done
  echo "ok: bonded sheet over $n ranks: $want"
done

cone=(bench --workload cone --start-time 0.15 --steps 1000 --warmup 0 --threads 1)
one=$("$icedem" "${cone[@]}" 2> /dev/null) || fail "cone, one process"
want=$(printf '%s' "$one" | field state_hash)
[ "$(printf '%s' "$one" | field bonds_broken_while_timed)" -gt 0 ] || fail "no bond broke: $one"
for n in 2 3 4; do
  out=$("${mpirun[@]}" -np $n "$icedem" "${cone[@]}" 2> /dev/null) || fail "cone, $n ranks"
  got=$(printf '%s' "$out" | field state_hash)
  [ "$got" = "$want" ] || fail "cone over $n ranks: $got, one process $want"
  [ "$(printf '%s' "$out" | field bonds_broken_while_timed)" = \
    "$(printf '%s' "$one" | field bonds_broken_while_timed)" ] || fail "cone over $n ranks: breaks differ"
  echo "ok: cone over $n ranks: $want"
done
# the cone from a state one process made (--state): every rank reads it; a missing state over
# ranks is refused (the state is made by one process), exit 2, one message
"$icedem" bench --workload cone --start-time 0.15 --state "$work/state.bin" --steps 1 --threads 1 \
  > /dev/null 2>&1 || fail "making the state"
one=$("$icedem" "${cone[@]}" --state "$work/state.bin") || fail "cone from the state, one process"
want=$(printf '%s' "$one" | field state_hash)
out=$("${mpirun[@]}" -np 2 "$icedem" "${cone[@]}" --state "$work/state.bin") || fail "cone from the state, 2 ranks"
got=$(printf '%s' "$out" | field state_hash)
[ "$got" = "$want" ] || fail "cone from the state over 2 ranks: $got, one process $want"
echo "ok: cone from a state file over 2 ranks: $want"
out=$("${mpirun[@]}" -np 2 "$icedem" "${cone[@]}" --state "$work/none.bin" 2>&1)
rc=$?
[ "$rc" -eq 2 ] || fail "missing state over 2 ranks: exit code $rc ($out)"
[ "$(printf '%s\n' "$out" | grep -c "icedem: error: option '--state'")" -eq 1 ] || fail "missing state: $out"
echo "ok: $(printf '%s' "$out" | head -c 100)..."
echo PASS
