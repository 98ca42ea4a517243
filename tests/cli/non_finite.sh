#!/usr/bin/env bash
# A time step far above the stability limit, and bonds too strong to break: the run stops with exit code 3 and a message naming
# the step, the particle and a smaller time step; the output so far is kept, and so is its last
# checkpoint, of the last finite state: resumed from it, the run stops again at the same step and
# particle.
# usage: non_finite.sh ICEDEM SCENARIO WORKDIR
set -u
icedem=$1 scenario=$2 work=$3
rm -rf "$work"
fail() { echo "FAIL: $*"; exit 1; }
err=$("$icedem" run "$scenario" --out "$work" --set run.time_step=2e-3 --set output.force_interval=2e-3 --set bond.strength=1e15 --set run.allow_unstable_time_step=true --set output.checkpoint_interval=2e-3 --quiet 2>&1)
rc=$?
echo "$err"
[ "$rc" -eq 3 ] || fail "exit code $rc, expected 3"
printf '%s' "$err" | grep -Eq 'step [0-9]+' || fail "no step in the message"
printf '%s' "$err" | grep -Eq 'particle' || fail "no particle in the message"
printf '%s' "$err" | grep -Eq 'time step' || fail "no suggested time step in the message"
grep -q '"status": "failed"' "$work/summary.json" || fail "summary status"
[ "$(wc -l < "$work/forces.csv")" -gt 1 ] || fail "forces.csv lost"
[ -s "$work/scenario.resolved.toml" ] || fail "resolved scenario lost"
# a checkpoint every step: the last one holds the step before the failure
[ -s "$work/checkpoint.bin" ] || fail "the last checkpoint is lost"
again=$("$icedem" run --resume --out "$work" --quiet 2>&1)
rc=$?
[ "$rc" -eq 3 ] && [ "$again" = "$err" ] ||
  fail "resumed from the last checkpoint: exit $rc, '$again' (expected 3 and '$err')"
echo PASS
