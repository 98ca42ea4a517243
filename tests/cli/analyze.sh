#!/usr/bin/env bash
# `icedem run` ends with the load analysis; `icedem analyze` redoes it with other choices and a
# measured reference; the figures land in analysis.json, summary.json, peaks.csv and psd.csv.
# usage: analyze.sh ICEDEM SCENARIO REFERENCE WORKDIR
set -u
icedem=$1 scenario=$2 reference=$3 work=$4
rm -rf "$work"
fail() { echo "FAIL: $*"; exit 1; }
"$icedem" run "$scenario" --out "$work" --quiet --set analysis.flexural_strength=60.6e3 \
  --set analysis.lowpass_frequency=0 || fail "run"
for f in analysis.json peaks.csv psd.csv; do [ -s "$work/$f" ] || fail "missing $f"; done
head -1 "$work/peaks.csv" | grep -q '^time_s,force_N,interval_s$' || fail "peaks.csv header"
head -1 "$work/psd.csv" | grep -q '^frequency_Hz,psd_N2_per_Hz$' || fail "psd.csv header"
for key in max_force_N mean_peak_force_N peak_force_std_N peak_count median_peak_interval_s \
           dominant_frequency_Hz broken_bonds particles bonds steps time_step_s wall_time_s \
           particle_steps_per_s iso19906_ralston_N iso19906_croasdale_N; do
  grep -q "\"$key\": [0-9]" "$work/summary.json" || fail "summary.json lacks $key"
done
peaks=$(($(wc -l < "$work/peaks.csv") - 1))
grep -q "\"peak_count\": $peaks," "$work/summary.json" || fail "peak_count is not the rows of peaks.csv ($peaks)"
# the analysed record is the interval means; the breaking events are breaking.csv's rows
grep -q '"load_record": "interval_mean"' "$work/analysis.json" || fail "load_record not interval_mean"
python3 - "$work" <<'PY' || fail "breaking length"
import csv, json, statistics, sys
a = json.load(open(sys.argv[1] + "/analysis.json"))
b = a["breaking_length"]
rows = list(csv.DictReader(open(sys.argv[1] + "/breaking.csv")))
assert b["events"] == len(rows) > 0, (b["events"], len(rows))
lengths = [float(r["breaking_length_m"]) for r in rows if r["breaking_length_m"]]
assert b["events_with_length"] == len(lengths)
assert abs(b["median_m"] - statistics.median(lengths)) <= 1e-5 * abs(b["median_m"]), b["median_m"]
assert all(int(r["piece_particles"]) >= b["min_piece"] for r in rows)
assert b["sheet_characteristic_length_m"] > 0 and b["ice_characteristic_length_m"] > 0
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["median_breaking_length_m"] == b["median_m"]
PY
# a higher floor keeps fewer peaks; the reference is compared
"$icedem" analyze "$work" --set analysis.lowpass_frequency=0 --set analysis.floor_fraction=0.9 \
  --reference "$reference" || fail "analyze"
fewer=$(($(wc -l < "$work/peaks.csv") - 1))
[ "$fewer" -lt "$peaks" ] || fail "floor 0.9 kept $fewer of $peaks peaks"
grep -q '"max_force_ratio"' "$work/analysis.json" || fail "no comparison with the reference"
grep -q '"floor_fraction": 0.9' "$work/analysis.json" || fail "the choice is not recorded"
# only analysis keys may change after the run
out=$("$icedem" analyze "$work" --set ice.length=1 2>&1); rc=$?
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q "changes only analysis" || fail "analyze --set ice.length: $rc $out"
echo PASS
