#!/usr/bin/env bash
# `mpirun -np N icedem run`: one simulation over N ranks (domain decomposition) writes the files
# of one process: forces.csv, breaks.csv and the snapshots byte for byte, on 2, 3 and 4
# ranks (oversubscribed), for the tiny cone breaking with water, the pieces' plate added mass and
# Weibull bonds; a checkpoint written by 3 ranks resumes on 2 and on one process, and one
# written by one process on 2 ranks, as one process's resume does; a run over ranks stopped by
# SIGTERM resumes to one process's files, and one whose rank 1 is killed stops and resumes; bad
# input (an existing folder, more ranks than the model has slabs for, a resume whose scenario no
# longer fits its checkpoint) stops every rank with one message and exit 2.
# usage: mpi_run.sh ICEDEM MPIEXEC SCENARIO WORKDIR
set -u
icedem=$1 mpiexec=$2 scenario=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
# shellcheck source=mpi_env.sh
source "$(dirname "$0")/mpi_env.sh"
mpirun=("$mpiexec" --oversubscribe)
sets=(--set 'ice.mass_model="solid"' --set water.plate_added_mass=true
      --set water.plate_added_mass_per_piece=true --set 'bond.strength_distribution="weibull"'
      --set bond.weibull_modulus=5 --threads 1 --quiet)
same() {  # same FOLDER_A FOLDER_B FILES...: byte for byte
  local a=$1 b=$2; shift 2
  for f in "$@"; do cmp -s "$a/$f" "$b/$f" || fail "$b/$f differs from $a/$f"; done
}

"$icedem" run "$scenario" --out "$work/one" --duration 0.12 "${sets[@]}" > /dev/null || fail "one process"
[ "$(wc -l < "$work/one/breaks.csv")" -gt 5 ] || fail "too few breaks to compare: $(wc -l < "$work/one/breaks.csv")"
snapshots=$(cd "$work/one" && ls snapshots/*.vtp)
[ "$(printf '%s\n' "$snapshots" | wc -l)" -gt 1 ] || fail "too few snapshots to compare"
for n in 2 3 4; do
  "${mpirun[@]}" -np $n "$icedem" run "$scenario" --out "$work/np$n" --duration 0.12 "${sets[@]}" \
    > /dev/null || fail "$n ranks"
  # shellcheck disable=SC2086
  same "$work/one" "$work/np$n" forces.csv breaks.csv $snapshots snapshots.pvd
  echo "ok: $n ranks write one process's forces.csv, breaks.csv and every snapshot"
done

# a run extended from 0.06 s to 0.12 s, as one process does it, against other rank counts
"$icedem" run "$scenario" --out "$work/ext" --duration 0.06 "${sets[@]}" > /dev/null || fail "ext"
"$icedem" run --resume --out "$work/ext" --duration 0.12 --quiet > /dev/null || fail "ext resume"
"${mpirun[@]}" -np 3 "$icedem" run "$scenario" --out "$work/3to2" --duration 0.06 "${sets[@]}" \
  > /dev/null || fail "3 ranks to 0.06 s"
cp -r "$work/3to2" "$work/3to1"
"${mpirun[@]}" -np 2 "$icedem" run --resume --out "$work/3to2" --duration 0.12 --quiet > /dev/null ||
  fail "resume on 2 ranks"
same "$work/ext" "$work/3to2" forces.csv breaks.csv
"$icedem" run --resume --out "$work/3to1" --duration 0.12 --quiet > /dev/null || fail "resume in one process"
same "$work/ext" "$work/3to1" forces.csv breaks.csv
"$icedem" run "$scenario" --out "$work/1to2" --duration 0.06 "${sets[@]}" > /dev/null || fail "1to2"
"${mpirun[@]}" -np 2 "$icedem" run --resume --out "$work/1to2" --duration 0.12 --quiet > /dev/null ||
  fail "resume of one process's checkpoint on 2 ranks"
same "$work/ext" "$work/1to2" forces.csv breaks.csv
echo "ok: checkpoints of 3 ranks resume on 2 and on one, one process's on 2"

# stopped by SIGTERM over 2 ranks (mpirun passes it on) after its first checkpoint (0.05 s of
# 1 s), resumed by one process
"$icedem" run "$scenario" --out "$work/full" --duration 1 "${sets[@]}" > /dev/null || fail "one process, 1 s"
"${mpirun[@]}" -np 2 "$icedem" run "$scenario" --out "$work/int" --duration 1 "${sets[@]}" \
  > /dev/null 2> "$work/int.err" &
pid=$!
for _ in $(seq 600); do [ -e "$work/int/checkpoint.bin" ] && break; sleep 0.05; done
kill -TERM $pid
wait $pid
grep -q '"status": "interrupted"' "$work/int/summary.json" ||
  fail "not interrupted (the run ended first?): $(cat "$work/int.err")"
"$icedem" run --resume --out "$work/int" --quiet > /dev/null || fail "resume after SIGTERM"
same "$work/full" "$work/int" forces.csv breaks.csv
echo "ok: a run over 2 ranks stopped by SIGTERM at $(grep -o "t = [0-9.]* s" "$work/int.err" | head -1) resumes to one process's files"

# rank 1 killed in mid-run (SIGKILL): mpirun stops the others, exit non-zero, the folder does not
# say completed; one process resumes from its last checkpoint to one process's files
"${mpirun[@]}" -np 2 "$icedem" run "$scenario" --out "$work/kill" --duration 1 "${sets[@]}" \
  > /dev/null 2> "$work/kill.err" &
pid=$!
for _ in $(seq 600); do [ -e "$work/kill/checkpoint.bin" ] && break; sleep 0.05; done
victim=""
for p in $(pgrep -f "icedem run $scenario --out $work/kill"); do
  if tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1'; then victim=$p; fi
done
[ -n "$victim" ] || fail "rank 1 not found"
kill -KILL "$victim"
wait $pid && fail "mpirun exited 0 after a rank was killed"
! grep -q '"status": "completed"' "$work/kill/summary.json" 2> /dev/null || fail "a killed run says completed"
"$icedem" run --resume --out "$work/kill" --quiet > /dev/null || fail "resume after a rank was killed"
same "$work/full" "$work/kill" forces.csv breaks.csv
echo "ok: rank 1 killed: the run stops, does not say completed, and resumes to one process's files"

# more ranks than slabs as wide as the halo: one message naming mpirun -np, exit 2, no folder
out=$("${mpirun[@]}" -np 20 "$icedem" run "$scenario" --out "$work/many" "${sets[@]}" 2>&1)
rc=$?
[ "$rc" -eq 2 ] || fail "20 ranks: exit code $rc ($out)"
[ "$(printf '%s\n' "$out" | grep -c "icedem: error: key 'mpirun -np': 20 ranks would cut")" -eq 1 ] ||
  fail "20 ranks: not one message naming mpirun -np: $out"
[ ! -e "$work/many" ] || fail "20 ranks: the refused run made its folder"
echo "ok: $(printf '%s' "$out" | head -c 110)..."

# a resume whose scenario no longer fits its checkpoint: one message, exit 2, nothing changed
sed -i 's/^tensile_strength = .*/tensile_strength = 150000.0/' "$work/np3/scenario.resolved.toml"
before=$(md5sum "$work/np3/forces.csv")
out=$("${mpirun[@]}" -np 2 "$icedem" run --resume --out "$work/np3" --duration 0.2 --quiet 2>&1)
rc=$?
[ "$rc" -eq 2 ] || fail "changed scenario over 2 ranks: exit code $rc ($out)"
[ "$(printf '%s\n' "$out" | grep -c 'icedem: error:.*checkpoint')" -eq 1 ] ||
  fail "changed scenario: not one message: $out"
[ "$(md5sum "$work/np3/forces.csv")" = "$before" ] || fail "the refused resume changed forces.csv"
echo "ok: $(printf '%s' "$out" | head -c 110)..."

# an existing folder without --force: one message, exit 2, nothing changed
before=$(md5sum "$work/np2/forces.csv")
out=$("${mpirun[@]}" -np 2 "$icedem" run "$scenario" --out "$work/np2" --duration 0.12 "${sets[@]}" 2>&1)
rc=$?
[ "$rc" -eq 2 ] || fail "existing folder over 2 ranks: exit code $rc ($out)"
[ "$(printf '%s\n' "$out" | grep -c 'icedem: error:')" -eq 1 ] || fail "not one message: $out"
[ "$(md5sum "$work/np2/forces.csv")" = "$before" ] || fail "the refused run changed the folder"
echo "ok: $(printf '%s' "$out" | head -c 100)..."
echo PASS
