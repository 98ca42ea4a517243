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
# a made-up run with breaks at known places: the cone (waterline radius 0.3 m) starts with its
# axis at x = -0.3 m and moves +x at 0.2 m/s; l_c = 0.4 m, D = 32 mm, the record from 0.5 s
syn="$work/synthetic"
mkdir -p "$syn"
cat > "$syn/scenario.resolved.toml" <<'TOML'
[ice]
particle_diameter = 0.032
length = 2.0
width = 1.5
[structure]
kind = "cone"
waterline_diameter = 0.6
position = [-0.3, 0.0, 0.0]
direction = [2.0, 0.0, 0.0]
velocity = 0.2
[water]
level = 0.0
[analysis]
start_time = 0.5
TOML
echo '{"breaking_length": {"sheet_characteristic_length_m": 0.4}}' > "$syn/analysis.json"
echo '{"status": "completed", "particles": 3000}' > "$syn/summary.json"
cat > "$syn/breaks.csv" <<'CSV'
time_s,step,bond,particle_i,particle_j,mode,x_m,y_m,z_m,sigma_Pa,tau_Pa,bending_sigma_Pa
0.1,1,0,0,1,tension,0.25,0,0,1,1,1
1.0,2,1,0,1,tension,0.25,0,0,1,1,1
1.0,2,2,0,1,tension,0.3,0,0,1,1,1
1.0,2,3,0,1,tension,0.5,0,0,1,1,1
1.0,2,4,0,1,tension,0.9,0,0,1,1,1
1.0,2,5,0,1,tension,-0.1,0.4,0.05,1,1,1
2.0,3,6,0,1,shear,0.1,-0.35,-0.06,1,1,1
CSV
cat > "$syn/breaking.csv" <<'CSV'
time_s,piece_particles,crack_bonds,crack_bonds_in_front,breaking_length_m
0.2,3,2,2,0.05
1.05,5,3,2,0.1
2.05,20,6,4,0.3
3.0,4,2,0,
CSV
printf 'time_s,force_N,interval_s\n1.0,10,\n2.0,30,1.0\n2.9,50,0.9\n' > "$syn/peaks.csv"
"$python" "$tool" "$syn" --out "$work/syn.json" > /dev/null || fail "tool on the made-up run"
"$python" - "$work" <<'PY' || fail "made-up run"
import json, sys
r = json.load(open(sys.argv[1] + "/syn.json"))[0]["runs"][0]
# 6 breaks from 0.5 s on: at the contact 2 (0.05 m ahead; 0.05 m beside the cone at 2 s), near 2
# (0.1 m ahead; 0.1 m beside), at bending range 1 (0.3 m), far 1 (0.7 m)
assert r["broken_bonds"] == 6, r
assert r["broken_bond_fraction"] == [2 / 6, 2 / 6, 1 / 6, 1 / 6], r["broken_bond_fraction"]
assert r["ridden_up_fraction"] == 1 / 6 and r["pushed_down_fraction"] == 1 / 6, r
# events from 0.5 s on with a length: 0.1 m (short) and 0.3 m (long, >= l_c / 2)
assert r["events"] == 2 and r["long_event_fraction"] == 0.5 and r["median_piece_particles"] == 12.5
assert (r["peaks_ended_short"], r["peaks_ended_long"], r["peaks_ended_none"]) == (1, 1, 1), r
assert (r["mean_peak_ended_short_N"], r["mean_peak_ended_long_N"],
        r["mean_peak_ended_none_N"]) == (10, 30, 50), r
# the median piece in plan area: 12.5 particles of 2 m x 1.5 m / 3000 particles each
assert abs(r["median_piece_area_m2"] - 12.5 * 3.0 / 3000) < 1e-15, r["median_piece_area_m2"]
PY
# --diameter 0.016: the contact zone ends at 2 D = 32 mm, so the two breaks 0.05 m from the cone
# are near, and the heights are binned at 8 mm and -24 mm (the breaks at 0.05 m and -0.06 m)
"$python" "$tool" "$syn" --diameter 0.016 --out "$work/syn-d.json" > /dev/null || fail "--diameter"
"$python" - "$work" <<'PY' || fail "--diameter numbers"
import json, sys
r = json.load(open(sys.argv[1] + "/syn-d.json"))[0]["runs"][0]
assert r["zone_edges_m"][0] == 0.032, r["zone_edges_m"]
assert r["broken_bond_fraction"] == [0, 4 / 6, 1 / 6, 1 / 6], r["broken_bond_fraction"]
assert r["ridden_up_fraction"] == 1 / 6 and r["pushed_down_fraction"] == 1 / 6, r
PY
"$python" "$tool" "$syn" --diameter 0 > /dev/null 2>&1 && fail "--diameter 0 was accepted"
# the table's half-widths have two digits and no exponent (120, not 1.2e+02)
"$python" - "$tool" <<'PY' || fail "number format"
import pathlib, sys
sys.path.insert(0, str(pathlib.Path(sys.argv[1]).parent))
from failure_map import fmt
assert fmt({"mean": 432.3, "ci95_half_width": 120.4}) == "432.3 +- 120", fmt({"mean": 432.3, "ci95_half_width": 120.4})
assert fmt({"mean": 0.137, "ci95_half_width": 0.0095}) == "0.137 +- 0.0095"
assert fmt({"mean": 1080, "ci95_half_width": None}) == "1080"
PY
echo PASS
