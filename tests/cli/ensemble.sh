#!/usr/bin/env bash
# `icedem ensemble`: every run folder is what `icedem run --set run.seed=K` writes; the statistics
# across the runs are those of runs.csv with Student's t intervals; the files do not depend on how
# many runs went at once; an ensemble stopped by SIGINT continues with --resume to the same files;
# bad input is refused with exit code 2 before anything is written.
# usage: ensemble.sh ICEDEM SCENARIO WORKDIR
set -u
icedem=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
# the strength scatter makes the realisations differ
opts=(--duration 0.15 --set bond.strength_distribution=weibull --set bond.weibull_modulus=5
      --set output.progress_interval=0.05)

"$icedem" ensemble "$scenario" --runs 3 --jobs 2 --out "$work/a" "${opts[@]}" 2> "$work/a.err" ||
  fail "ensemble: $(cat "$work/a.err")"
grep -q 'run-002 (seed 2) completed' "$work/a.err" || fail "no progress line: $(cat "$work/a.err")"
grep -q 'run-00[123] (seed [123]): t = .* s of 0.15 s' "$work/a.err" ||
  fail "no progress line of a run under way: $(cat "$work/a.err")"
for f in ensemble.json ensemble.csv runs.csv pooled-peaks.csv run-001/forces.csv run-003/analysis.json; do
  [ -s "$work/a/$f" ] || fail "missing $f"
done
# a run of the ensemble is a normal run with that seed
"$icedem" run "$scenario" --out "$work/single" "${opts[@]}" --set run.seed=2 --quiet || fail "single run"
for f in scenario.resolved.toml forces.csv breaks.csv peaks.csv analysis.json psd.csv; do
  cmp "$work/single/$f" "$work/a/run-002/$f" || fail "run-002/$f differs from icedem run --set run.seed=2"
done
# one run at a time: the same files
"$icedem" ensemble "$scenario" --runs 3 --jobs 1 --out "$work/b" "${opts[@]}" --quiet > /dev/null ||
  fail "ensemble --jobs 1"
for f in ensemble.json ensemble.csv runs.csv pooled-peaks.csv run-003/forces.csv; do
  cmp "$work/a/$f" "$work/b/$f" || fail "$f differs between --jobs 2 and --jobs 1"
done
# the same command with --resume: the finished ensemble is kept as it is
before=$(md5sum "$work/a/run-001/forces.csv" "$work/a/ensemble.json")
"$icedem" ensemble "$scenario" --runs 3 --jobs 2 --out "$work/a" "${opts[@]}" --resume > /dev/null \
  2> "$work/again.err" || fail "resume of a finished ensemble: $(cat "$work/again.err")"
grep -q 'started\|resumed' "$work/again.err" && fail "a finished run ran again: $(cat "$work/again.err")"
[ "$(md5sum "$work/a/run-001/forces.csv" "$work/a/ensemble.json")" = "$before" ] ||
  fail "resuming a finished ensemble changed it"
# a completed run whose files were damaged since is not counted as completed: --resume checks
# each one as `icedem run --resume` does, names the file and changes nothing
for damage in "rm FILE" "truncate -s -10 FILE" "truncate -s +1 FILE"; do
  rm -rf "$work/damaged" && cp -r "$work/a" "$work/damaged"
  ${damage/FILE/$work/damaged/run-002/forces.csv}
  before=$(cd "$work/damaged" && find . -type f | sort | xargs md5sum)
  out=$("$icedem" ensemble --resume --out "$work/damaged" 2>&1 > /dev/null); rc=$?
  [ "$rc" -eq 2 ] && printf '%s' "$out" |
    grep -q "^icedem: error: option '--resume': run-002 says it completed, but .*run-002/forces.csv: " ||
    fail "resume after '$damage' of a completed run's forces.csv: exit $rc: $out"
  [ "$(cd "$work/damaged" && find . -type f | sort | xargs md5sum)" = "$before" ] ||
    fail "a refused resume changed the ensemble ($damage)"
done
rm -rf "$work/damaged"
# the statistics are those of the runs, with t_{0.975,2} = 4.302653
python3 - "$work/a" <<'PY' || fail "statistics"
import csv, json, math, sys
d = sys.argv[1]
runs = list(csv.DictReader(open(d + "/runs.csv")))
assert [r["seed"] for r in runs] == ["1", "2", "3"] and all(r["state"] == "completed" for r in runs)
e = json.load(open(d + "/ensemble.json"))
assert e["status"] == "completed" and e["completed_runs"] == 3, e["status"]
rows = {r["statistic"]: r for r in csv.DictReader(open(d + "/ensemble.csv"))}
for name in ("max_force_N", "mean_peak_force_N", "broken_bonds"):
    v = [float(r[name]) for r in runs]
    m = sum(v) / 3
    s = math.sqrt(sum((x - m) ** 2 for x in v) / 2)
    st = e["statistics"][name]
    assert abs(st["mean"] - m) <= 1e-6 * abs(m), (name, st["mean"], m)  # runs.csv: 7 digits
    assert abs(st["std"] - s) <= 1e-6 * abs(m) + 1e-9, (name, st["std"], s)
    assert abs(st["ci95_half_width"] - 4.302653 * s / math.sqrt(3)) <= 1e-5 * abs(m) + 1e-9, name
    assert abs(float(rows[name]["mean"]) - m) <= 1e-6 * abs(m), name
assert len(set(float(r["max_force_N"]) for r in runs)) > 1, "the runs are all the same"
peaks = list(csv.DictReader(open(d + "/pooled-peaks.csv")))
count = sum(len(list(csv.DictReader(open(f"{d}/run-00{k}/peaks.csv")))) for k in (1, 2, 3))
assert len(peaks) == count == e["pooled"]["peak_force_N"]["count"], (len(peaks), count)
assert sum(e["pooled"]["peak_force_N"]["histogram"]["counts"]) == count
# the breaking lengths: each run's median, and all the events pooled
assert e["statistics"]["median_breaking_length_m"]["n"] == 3
events = sum(len([r for r in csv.DictReader(open(f"{d}/run-00{k}/breaking.csv")) if r["breaking_length_m"]])
             for k in (1, 2, 3))
assert e["pooled"]["breaking_length_m"]["count"] == events > 0, events
print("statistics OK")
PY
# stopped by SIGINT in its second run, then resumed: the same files as without the stop
"$icedem" ensemble "$scenario" --runs 3 --jobs 1 --out "$work/stop" "${opts[@]}" \
  --set output.checkpoint_interval=0.02 --quiet > /dev/null 2> "$work/stop.err" &
pid=$!
for _ in $(seq 1 600); do
  [ -f "$work/stop/run-002/forces.csv" ] && [ "$(wc -l < "$work/stop/run-002/forces.csv")" -gt 40 ] && break
  sleep 0.05
done
kill -INT "$pid"
wait "$pid"
rc=$?
[ "$rc" -eq 130 ] || fail "SIGINT: exit code $rc, expected 130 ($(cat "$work/stop.err"))"
grep -q 'continue with: icedem ensemble --resume' "$work/stop.err" || fail "no advice to resume"
grep -q '"status": "incomplete"' "$work/stop/ensemble.json" || fail "stopped ensemble not 'incomplete'"
grep -q '"status": "interrupted"' "$work/stop/run-002/summary.json" || fail "run-002 not interrupted"
[ ! -e "$work/stop/run-003" ] || fail "run-003 started after the stop"
"$icedem" ensemble --resume --out "$work/stop" 2> "$work/resume.err" > /dev/null ||
  fail "resume: $(cat "$work/resume.err")"
grep -q 'run-002 (seed 2) resumed' "$work/resume.err" || fail "run-002 not resumed: $(cat "$work/resume.err")"
grep -q 'run-001' "$work/resume.err" && fail "the finished run-001 ran again"
"$icedem" ensemble "$scenario" --runs 3 --jobs 1 --out "$work/whole" "${opts[@]}" \
  --set output.checkpoint_interval=0.02 --quiet > /dev/null || fail "uninterrupted ensemble"
for f in ensemble.csv runs.csv pooled-peaks.csv run-002/forces.csv run-002/breaks.csv; do
  cmp "$work/whole/$f" "$work/stop/$f" || fail "resumed: $f differs"
done
# bad input: exit code 2, one message, nothing written
expect() {  # expect REGEX ARGS...: exit code 2 and the message
  local regex=$1
  shift
  out=$("$icedem" ensemble "$@" 2>&1)
  rc=$?
  [ "$rc" -eq 2 ] || fail "ensemble $*: exit code $rc, expected 2 ($out)"
  printf '%s' "$out" | grep -q -- "$regex" || fail "ensemble $*: '$out' does not say '$regex'"
}
expect "give the number of runs" "$scenario" --out "$work/bad1" "${opts[@]}"
expect "depends on run.seed" "$scenario" --runs 2 --out "$work/bad2" --duration 0.1
# a sheet with nothing random has realisations where the structure's start is scattered across
# its drive: each run draws its own shift, within the scatter, into its resolved position
"$icedem" ensemble "$scenario" --runs 2 --jobs 2 --out "$work/shift" --duration 0.02 \
  --set structure.lateral_scatter=0.005 --quiet > /dev/null 2> "$work/shift.err" ||
  fail "ensemble with structure.lateral_scatter: $(cat "$work/shift.err")"
"$icedem" check "$scenario" > "$work/unshifted.toml" || fail "check"
python3 - "$work/shift" "$work/unshifted.toml" <<'PY' || fail "lateral scatter"
import sys, tomllib
d, plain = sys.argv[1], tomllib.load(open(sys.argv[2], "rb"))["structure"]["position"]
y = []
for run in ("run-001", "run-002"):
    r = tomllib.load(open(f"{d}/{run}/scenario.resolved.toml", "rb"))
    p = r["structure"]["position"]
    assert p[0] == plain[0] and p[2] == plain[2] and abs(p[1] - plain[1]) <= 0.005, (run, p)
    assert "lateral_scatter" not in r["structure"], run  # read back, it is not drawn again
    assert "lateral_scatter = 0.005 m" in r["provenance"]["start_shift"], run
    y.append(p[1])
assert y[0] != y[1], y
PY
expect "sets the seed of each run" "$scenario" --runs 2 --out "$work/bad3" "${opts[@]}" --set run.seed=4
expect "seed 3 is given twice" "$scenario" --seeds 3,5,3 --out "$work/bad4" "${opts[@]}"
expect "exists; use --force" "$scenario" --runs 3 --out "$work/a" "${opts[@]}"
expect "holds no ensemble" --resume --out "$work/single"
expect "resume it with the same" "$scenario" --runs 5 --resume --out "$work/a"
for k in 1 2 3 4; do [ ! -e "$work/bad$k" ] || fail "bad$k was written"; done
# a scenario file changed since the ensemble started: its resume is refused
cp "$scenario" "$work/s.toml"
"$icedem" ensemble "$work/s.toml" --runs 2 --out "$work/changed" --duration 0.01 --quiet \
  --set bond.strength_distribution=weibull --set bond.weibull_modulus=5 > /dev/null || fail "short ensemble"
sed -i 's/^velocity = 0.5$/velocity = 0.4/' "$work/s.toml"
grep -q '^velocity = 0.4$' "$work/s.toml" || fail "the test did not change the scenario"
expect "changed since the ensemble was started" --resume --out "$work/changed"
# runs that fail (a non-finite state) are named and left out; the command exits with 3
out=$("$icedem" ensemble "$scenario" --runs 2 --out "$work/failing" --quiet "${opts[@]}" \
  --set run.time_step=2e-3 --set output.force_interval=2e-3 --set run.allow_unstable_time_step=true \
  --set bond.strength=1e15 2>&1 > /dev/null)
rc=$?
[ "$rc" -eq 3 ] || fail "failing runs: exit code $rc, expected 3 ($out)"
printf '%s' "$out" | grep -q 'run-001 (seed 1) failed' || fail "the failed run is not named: $out"
python3 - "$work/failing/ensemble.json" <<'PY' || fail "failed runs in ensemble.json"
import json, sys
e = json.load(open(sys.argv[1]))
assert e["completed_runs"] == 0 and e["statistics"]["max_force_N"]["n"] == 0, e["completed_runs"]
assert [r["state"] for r in e["run_states"]] == ["failed", "failed"]
assert "message" in e["run_states"][0]
PY
# a run that cannot start on resume (its folder holds a foreign file) stays failed: exit code 3
"$icedem" ensemble "$scenario" --runs 2 --out "$work/foreign" --duration 0.01 --quiet \
  --set bond.strength_distribution=weibull --set bond.weibull_modulus=5 > /dev/null || fail "foreign"
rm -rf "$work/foreign/run-002"
mkdir "$work/foreign/run-002"
touch "$work/foreign/run-002/mine.txt"
out=$("$icedem" ensemble --resume --out "$work/foreign" --quiet 2>&1 > /dev/null)
rc=$?
[ "$rc" -eq 3 ] || fail "a run that could not start: exit code $rc, expected 3 ($out)"
python3 - "$work/foreign/ensemble.json" <<'PY' || fail "the failure is not in ensemble.json"
import json, sys
e = json.load(open(sys.argv[1]))
assert [r["state"] for r in e["run_states"]] == ["completed", "failed"], e["run_states"]
assert "mine.txt" in e["run_states"][1]["message"], e["run_states"][1]
PY
# --seeds names the runs; --force replaces an ensemble
"$icedem" ensemble "$scenario" --seeds 7,2 --out "$work/a" --force "${opts[@]}" --quiet > /dev/null ||
  fail "--seeds with --force"
[ -d "$work/a/run-007" ] && [ -d "$work/a/run-002" ] && [ ! -e "$work/a/run-001" ] ||
  fail "--seeds 7,2 --force: $(ls "$work/a")"
echo PASS
