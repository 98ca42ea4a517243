#!/usr/bin/env bash
# tools/failure_map.py on a run of the tiny cone: every broken bond falls in one distance zone,
# the peaks are split by what ends them, and an ensemble folder of that run gives the same.
# usage: failure_map.sh ICEDEM SCENARIO PYTHON TOOL WORKDIR
set -u
icedem=$1 scenario=$2 python=$3 tool=$4 work=$5
rm -rf "$work"
fail() { echo "FAIL: $*"; exit 1; }
"$icedem" run "$scenario" --out "$work/ens/run-001" --quiet || fail "run"
"$python" "$tool" "$work/ens/run-001" --out "$work/one.json" > "$work/one.md" || fail "tool on a run"
"$python" "$tool" "$work/ens" > "$work/ens.md" || fail "tool on an ensemble folder"
grep -q '^| broken_bonds | ' "$work/one.md" || fail "no table"
"$python" - "$work" <<'PY' || fail "numbers"
import csv, json, math, sys
w = sys.argv[1]
one = json.load(open(w + "/one.json"))[0]
r = one["runs"][0]
breaks = list(csv.DictReader(open(w + "/ens/run-001/breaks.csv")))
assert r["broken_bonds"] == len(breaks) > 0, r["broken_bonds"]
assert abs(sum(r["broken_bond_fraction"]) - 1.0) < 1e-12, r["broken_bond_fraction"]
peaks = list(csv.DictReader(open(w + "/ens/run-001/peaks.csv")))
assert r["peaks"] == len(peaks) > 0
assert r["peaks_ended_short"] + r["peaks_ended_long"] + r["peaks_ended_none"] == len(peaks)
events = [e for e in csv.DictReader(open(w + "/ens/run-001/breaking.csv")) if e["breaking_length_m"]]
assert r["events"] == len(events)
# the tiny cone's sheet is square: its characteristic length is the lattice's
a = json.load(open(w + "/ens/run-001/analysis.json"))
assert r["characteristic_length_m"] == a["breaking_length"]["sheet_characteristic_length_m"]
ens = json.load(open(w + "/ens/failure-map.json"))[0]
assert ens["statistics"]["broken_bonds"]["mean"] == len(breaks)
assert ens["statistics"]["broken_bonds"]["n"] == 1
PY
echo PASS
