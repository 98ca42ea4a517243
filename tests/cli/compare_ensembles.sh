#!/usr/bin/env bash
# tools/compare_ensembles.py: the Welch interval of a difference of means against the closed
# form, the verdicts, --only's exit code, and one run against a prediction interval (--run).
# usage: compare_ensembles.sh PYTHON TOOL WORKDIR
set -u
python=$1 tool=$2 work=$3
rm -rf "$work" && mkdir -p "$work/a" "$work/b" "$work/c"
fail() { echo "FAIL: $*"; exit 1; }
ens() {  # ens FOLDER MAX_VALUES MEAN_PEAK_VALUES
  cat > "$1/ensemble.json" <<JSON
{"status": "completed", "completed_runs": 3, "statistics": {
 "max_force_N": {"values": [$2]}, "mean_peak_force_N": {"values": [$3]}}}
JSON
}
ens "$work/a" "1, 2, 3" "10, 10, 10"
ens "$work/b" "4, 5, 6" "10, 10, 10"
ens "$work/c" "1.5, 2.5, 3.5" "11, 12, 13"
"$python" "$tool" "$work/a" "$work/b" --out "$work/ab.json" > "$work/ab.md" || fail "a b"
"$python" - "$work" <<'PY' || fail "numbers"
import json, math, sys
rows = {r["statistic"]: r for r in json.load(open(sys.argv[1] + "/ab.json"))["rows"]}
m = rows["max_force_N"]
# equal variances 1 and n = 3: se = sqrt(2/3), Welch df = 4, t_0.975(4) = 2.776445
assert abs(m["difference"] - 3.0) < 1e-12, m
assert abs(m["df"] - 4.0) < 1e-12, m
assert abs(m["half_width"] - 2.776445 * math.sqrt(2.0 / 3.0)) < 1e-5, m
assert m["verdict"] == "differ", m
p = rows["mean_peak_force_N"]  # no scatter, no difference
assert p["difference"] == 0.0 and p["half_width"] == 0.0 and p["verdict"] == "agree", p
PY
"$python" "$tool" "$work/a" "$work/c" --only max_force_N > "$work/ac.md" || fail "a c should agree"
grep -q "^PASS" "$work/ac.md" || fail "no PASS line"
"$python" "$tool" "$work/a" "$work/b" --only max_force_N > "$work/ab2.md" && fail "a b should differ"
grep -q "^FAIL: max_force_N" "$work/ab2.md" || fail "no FAIL line"
"$python" "$tool" "$work/a" "$work/c" --only mean_peak_force_N,peak_count > "$work/ac2.md" &&
  fail "a statistic that is not there must fail the check"
# --chain: each ensemble's mean with its Student-t interval, each step's Welch interval
"$python" "$tool" --chain "$work/a" "$work/b" "$work/c" --labels A,B,C --out "$work/chain.json" \
  > "$work/chain.md" || fail "chain"
grep -q "^| B | 3 | 5 +- 2.5 | +3 +- 2.3 | differ |" "$work/chain.md" ||
  fail "chain table: $(cat "$work/chain.md")"
"$python" - "$work" <<'PY' || fail "chain numbers"
import json, math, sys
t = json.load(open(sys.argv[1] + "/chain.json"))
assert t["labels"] == ["A", "B", "C"], t["labels"]
a, b, c = t["statistics"]["max_force_N"]
# n = 3, sd 1: t_0.975(2) = 4.302653 / sqrt(3); the first row has no step
assert a["mean"] == 2.0 and abs(a["half_width"] - 4.302653 / math.sqrt(3)) < 1e-5 and "step" not in a
assert abs(b["step"]["difference"] - 3.0) < 1e-12 and b["step"]["verdict"] == "differ", b
assert abs(b["step"]["half_width"] - 2.776445 * math.sqrt(2.0 / 3.0)) < 1e-5, b
assert abs(c["step"]["difference"] + 2.5) < 1e-12 and c["step"]["verdict"] == "differ", c
p = t["statistics"]["mean_peak_force_N"]
# B has no scatter: the step's Welch df is C's n - 1 = 2, its half-width C's own interval
assert p[1]["step"]["verdict"] == "agree" and abs(p[2]["step"]["df"] - 2.0) < 1e-12, p
assert abs(p[2]["step"]["half_width"] - 4.302653 / math.sqrt(3)) < 1e-5, p
assert p[2]["step"]["verdict"] == "agree", p  # +2 within +- 2.48
PY
"$python" "$tool" --chain "$work/a" "$work/c" --only max_force_N > "$work/chain-ac.md" ||
  fail "a c should agree in a chain"
grep -q "^PASS" "$work/chain-ac.md" || fail "chain: no PASS line"
"$python" "$tool" --chain "$work/a" "$work/c" "$work/b" --labels A,C,B --only max_force_N \
  > "$work/chain-acb.md" && fail "the step C -> B differs"
grep -q "^FAIL: max_force_N (B)" "$work/chain-acb.md" || fail "chain: no FAIL line"
"$python" "$tool" --chain "$work/a" "$work/b" --labels A > /dev/null 2> "$work/lab.err" &&
  fail "one label for two ensembles was accepted"
grep -q "1 labels for 2 ensembles" "$work/lab.err" || fail "labels message: $(cat "$work/lab.err")"
"$python" "$tool" "$work/a" "$work/b" "$work/c" > /dev/null 2>&1 && fail "three ensembles without --chain"
mkdir -p "$work/d" && echo '{"status": "running"}' > "$work/d/ensemble.json"
"$python" "$tool" "$work/a" "$work/d" > /dev/null 2> "$work/d.err" && fail "an unfinished ensemble was compared"
grep -q "not finished" "$work/d.err" || fail "no message for the unfinished ensemble: $(cat "$work/d.err")"
# --run: one run against the ensemble's 95 % prediction interval for one run; a: max 1, 2, 3
# (n = 3, sd 1): 2 +- t_0.975(2) sqrt(1 + 1/3) = 2 +- 4.968; mean peak 10, 10, 10 (sd 0)
run() {  # run FOLDER MAX PEAK_COUNT MEAN_PEAK
  mkdir -p "$1"
  echo "{\"max_force_N\": $2, \"peak_count\": $3, \"mean_peak_force_N\": $4}" > "$1/analysis.json"
  echo '{"status": "completed", "broken_bonds": 7}' > "$1/summary.json"
}
run "$work/r1" 6.5 3 10
run "$work/r2" 7.5 3 10
run "$work/r3" 2 0 0
"$python" "$tool" "$work/a" --run "$work/r1" --only max_force_N,mean_peak_force_N \
  --out "$work/r1.json" > "$work/r1.md" || fail "r1 lies inside: $(cat "$work/r1.md")"
grep -q "^| max_force_N | 6.5 | 2 (3) | -2.968 to 6.968 | +4.5 | inside |" "$work/r1.md" ||
  fail "run table: $(cat "$work/r1.md")"
"$python" - "$work" <<'PY' || fail "run numbers"
import json, math, sys
rows = {r["statistic"]: r for r in json.load(open(sys.argv[1] + "/r1.json"))["rows"]}
m = rows["max_force_N"]
assert abs(m["half_width"] - 4.302653 * math.sqrt(4.0 / 3.0)) < 1e-5 and m["sd"] == 1.0, m
p = rows["mean_peak_force_N"]
assert p["half_width"] == 0.0 and p["verdict"] == "inside", p
PY
"$python" "$tool" "$work/a" --run "$work/r2" --only max_force_N > "$work/r2.md" &&
  fail "r2 lies outside"
grep -q "^FAIL: max_force_N" "$work/r2.md" || fail "r2: no FAIL line: $(cat "$work/r2.md")"
# a run without a peak has no mean peak: it cannot be compared on it
"$python" "$tool" "$work/a" --run "$work/r3" --only mean_peak_force_N > "$work/r3.md" &&
  fail "a run without peaks was compared on its mean peak"
grep -q "^| mean_peak_force_N | | | | | missing |" "$work/r3.md" || fail "r3: $(cat "$work/r3.md")"
"$python" "$tool" "$work/a" --run "$work/nothing" > /dev/null 2> "$work/n.err" &&
  fail "a folder without analysis.json was accepted"
grep -q "no analysis of the run" "$work/n.err" || fail "no-analysis message: $(cat "$work/n.err")"
"$python" "$tool" "$work/a" "$work/b" --run "$work/r1" > /dev/null 2>&1 &&
  fail "--run with two ensembles was accepted"
# a run that did not complete is not compared (icedem ensemble counts completed runs only)
run "$work/r4" 2 3 10
echo '{"status": "stopped", "broken_bonds": 7}' > "$work/r4/summary.json"
"$python" "$tool" "$work/a" --run "$work/r4" > /dev/null 2> "$work/r4.err" &&
  fail "a stopped run was compared"
grep -q "not completed (status 'stopped')" "$work/r4.err" || fail "r4: $(cat "$work/r4.err")"
echo PASS
