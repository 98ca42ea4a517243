#!/usr/bin/env bash
# `mpirun -np N icedem ensemble`: the runs spread over the ranks (run k on rank k mod N) give the
# same files as one process, for 2 and 3 ranks (oversubscribed); a rank count above the runs
# leaves ranks idle; a folder that rank 0 refuses stops every rank with its message and exit 2;
# the commands but run and bench (one simulation over ranks: cli/mpi_run.sh, cli/mpi_bench.sh)
# refuse several ranks.
# usage: mpi_ensemble.sh ICEDEM MPIEXEC SCENARIO WORKDIR
set -u
icedem=$1 mpiexec=$2 scenario=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
# shellcheck source=mpi_env.sh
source "$(dirname "$0")/mpi_env.sh"
mpirun=("$mpiexec" --oversubscribe)
opts=(--duration 0.1 --set bond.strength_distribution=weibull --set bond.weibull_modulus=5)

"$icedem" ensemble "$scenario" --runs 4 --jobs 1 --out "$work/one" "${opts[@]}" --quiet > "$work/one.out" ||
  fail "one process"
for n in 2 3 5; do
  "${mpirun[@]}" -np $n "$icedem" ensemble "$scenario" --runs 4 --out "$work/np$n" "${opts[@]}" \
    > "$work/np$n.out" 2> "$work/np$n.err" || fail "mpirun -np $n: $(cat "$work/np$n.err")"
  grep -q "on each of $n MPI ranks" "$work/np$n.err" || fail "-np $n: no ranks in $(cat "$work/np$n.err")"
  # counted as occurrences, not line starts: the ranks' stderr lines may interleave
  [ "$(grep -o 'ensemble of [0-9]* run(s) of' "$work/np$n.err" | wc -l)" -eq 1 ] ||
    fail "-np $n: the header not once: $(cat "$work/np$n.err")"
  for f in ensemble.csv runs.csv pooled-peaks.csv; do
    cmp "$work/one/$f" "$work/np$n/$f" || fail "-np $n: $f differs from one process's"
  done
  for k in 1 2 3 4; do
    for f in forces.csv breaks.csv summary.json; do
      [ "$f" = summary.json ] && continue  # its wall times differ
      cmp "$work/one/run-00$k/$f" "$work/np$n/run-00$k/$f" || fail "-np $n: run-00$k/$f differs"
    done
  done
  [ "$(sed 's/; results in .*//' "$work/one.out")" = "$(sed 's/; results in .*//' "$work/np$n.out")" ] ||
    fail "-np $n: the result line differs"
  grep -q '"completed_runs": 4' "$work/np$n/ensemble.json" || fail "-np $n: not 4 completed runs"
  echo "ok: -np $n gives one process's files"
done
# --resume over ranks of a finished ensemble: no run runs again, nothing changes
before=$(md5sum "$work/np3/run-002/forces.csv" "$work/np3/ensemble.csv")
"${mpirun[@]}" -np 2 "$icedem" ensemble --resume --out "$work/np3" > /dev/null 2> "$work/resume.err" ||
  fail "resume over 2 ranks: $(cat "$work/resume.err")"
grep -q 'started\|resumed' "$work/resume.err" && fail "a finished run ran again: $(cat "$work/resume.err")"
[ "$(md5sum "$work/np3/run-002/forces.csv" "$work/np3/ensemble.csv")" = "$before" ] ||
  fail "resuming a finished ensemble over 2 ranks changed it"
echo "ok: --resume over 2 ranks keeps a finished ensemble"
# rank 0 refuses an existing folder without --force: every rank stops, one message, exit 2
out=$("${mpirun[@]}" -np 2 "$icedem" ensemble "$scenario" --runs 4 --out "$work/np2" "${opts[@]}" 2>&1)
rc=$?
[ "$rc" -eq 2 ] || fail "existing folder over 2 ranks: exit code $rc ($out)"
[ "$(printf '%s\n' "$out" | grep -c 'icedem: error:')" -eq 1 ] || fail "not one message: $out"
printf '%s' "$out" | grep -q -- "--out\|--force" || fail "the message does not name --out/--force: $out"
echo "ok: $out"
# the commands that run neither an ensemble nor one simulation over ranks refuse several ranks
out=$("${mpirun[@]}" -np 2 "$icedem" check "$scenario" 2>&1)
rc=$?
[ "$rc" -eq 2 ] || fail "check over 2 ranks: exit code $rc ($out)"
printf '%s' "$out" | grep -q "icedem check was started as 2 MPI ranks: only .icedem run. and .icedem bench. run one simulation over several ranks" ||
  fail "check over 2 ranks: $out"
[ "$(printf '%s\n' "$out" | grep -c 'icedem: error:')" -eq 1 ] || fail "check over 2 ranks: not one message: $out"
echo "ok: $(printf '%s' "$out" | head -c 120)..."
# one rank under mpirun is a plain run
"${mpirun[@]}" -np 1 "$icedem" run "$scenario" --out "$work/run1" --duration 0.01 --quiet > /dev/null ||
  fail "run under mpirun -np 1"
echo PASS
