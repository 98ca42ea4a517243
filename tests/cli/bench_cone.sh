#!/usr/bin/env bash
# `icedem bench --workload cone`: the shortened HSVA case is stepped to --start-time, its state
# kept in --state; a second bench starts from that state, and the same steps give the same state
# on 1 and 2 threads; a state of another time, a file that is not one, a folder, or a start time
# that is not a finite number is refused (exit 2).
# usage: bench_cone.sh ICEDEM WORKDIR
set -u
icedem=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
state="$work/state.ckpt"
"$icedem" bench --workload cone --start-time 0.02 --steps 20 --warmup 0 --threads 1 \
  --state "$state" > "$work/made.json" 2> "$work/made.err" || fail "bench (making the state)"
[ -s "$state" ] || fail "no state file"
grep -q "making the mid-breaking state" "$work/made.err" || fail "no progress while making it"
for t in 1 2; do
  "$icedem" bench --workload cone --start-time 0.02 --steps 20 --warmup 0 --threads $t \
    --state "$state" > "$work/t$t.json" || fail "bench from the state, $t threads"
done
python3 - "$work" <<'PY' || fail "JSON"
import json, sys
w = sys.argv[1]
made, t1, t2 = (json.load(open(f"{w}/{n}.json")) for n in ("made", "t1", "t2"))
for j in (made, t1, t2):
    assert j["workload"] == "cone" and j["particles"] == 7348, j["particles"]
    assert j["steps"] == 20 and j["particle_steps_per_s"] > 0
    assert abs(j["start_time_s"] - 0.02) < 1e-12
    assert set(j["profile"]["stages"]) >= {"bonds", "contacts", "structures", "water"}
assert made["state_made"] and not t1["state_made"] and not t2["state_made"]
assert "state_making_seconds" in made and "state_making_seconds" not in t1
# made and stepped, or read and stepped: the same 20 steps from the same state
assert made["state_hash"] == t1["state_hash"] == t2["state_hash"], (made["state_hash"], t1["state_hash"], t2["state_hash"])
assert t2["threads"] == 2 and t1["threads"] == 1
PY
"$icedem" bench --workload cone --start-time 0.05 --steps 5 --state "$state" 2> "$work/e1" &&
  fail "a state of another time was taken"
grep -q "not at --start-time" "$work/e1" || fail "no message for the time: $(cat "$work/e1")"
echo junk > "$work/junk.ckpt"
"$icedem" bench --workload cone --start-time 0.02 --steps 5 --state "$work/junk.ckpt" 2> "$work/e2"
[ $? -eq 2 ] || fail "a junk state: exit code"
grep -q "junk.ckpt" "$work/e2" || fail "the junk file is not named: $(cat "$work/e2")"
"$icedem" bench --workload cone --start-time 0.02 --state "$work/no/such/folder/s.ckpt" 2> "$work/e3"
[ $? -eq 2 ] && grep -q "does not exist" "$work/e3" || fail "a state in a missing folder: $(cat "$work/e3")"
"$icedem" bench --workload plate 2> /dev/null; [ $? -eq 2 ] || fail "an unknown workload: exit 2"
# a folder as the state: one message with the option, not a stream's own text
mkdir -p "$work/folder"
"$icedem" bench --workload cone --start-time 0.02 --steps 5 --state "$work/folder" 2> "$work/e4"
[ $? -eq 2 ] && grep -q "^icedem: error: option '--state': '.*folder' is a folder" "$work/e4" ||
  fail "a folder as the state: $(cat "$work/e4")"
# a start time that is not a number of seconds is refused before any step (NaN once passed the
# range check and made ~9e18 steps)
for t in nan inf -inf 1e999; do
  timeout 20 "$icedem" bench --workload cone --start-time="$t" --steps 10 2> "$work/e5"
  [ $? -eq 2 ] && grep -q "^icedem: error: --start-time: must be a number from 0 to 8, not $t" "$work/e5" ||
    fail "--start-time $t: $(cat "$work/e5")"
done
echo PASS
