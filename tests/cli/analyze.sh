#!/usr/bin/env bash
# `icedem run` ends with the load analysis; `icedem analyze` redoes it with other choices and a
# measured reference; the figures land in analysis.json, summary.json, peaks.csv and psd.csv. A
# damaged forces.csv (cut, rows repeated or missing, a value too large) and a low-pass above the
# record's Nyquist frequency are refused with the file and line named.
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
# a damaged record is refused with the file and line named (exit 2), and the analysis files of the
# whole record stay as they were
damaged() {  # damaged NAME REGEX COMMAND...: a copy of the run whose forces.csv COMMAND rewrote
  local name=$1 regex=$2
  shift 2
  rm -rf "$work-$name" && cp -r "$work" "$work-$name"
  "$@" < "$work/forces.csv" > "$work-$name/forces.csv"
  local before out rc
  before=$(md5sum < "$work-$name/analysis.json")
  out=$("$icedem" analyze "$work-$name" 2>&1); rc=$?
  [ "$rc" -eq 2 ] && printf '%s' "$out" | grep -Eq -- "^icedem: error: .*$regex" ||
    fail "analyze of a forces.csv $name: exit $rc: $out (expected /$regex/)"
  [ "$(md5sum < "$work-$name/analysis.json")" = "$before" ] || fail "$name: analysis.json changed"
  rm -rf "$work-$name"
}
rows=$(wc -l < "$work/forces.csv")
damaged "cut at a line end" "forces.csv:$((rows - 5)): the record ends at t = .* s, but the run completed at .* s \(summary.json\): it was cut" head -n -5
damaged "cut inside a row" "forces.csv:$rows: the row is cut short \(no line end\)" head -c -3
damaged "without its last line end" "forces.csv:$rows: the row is cut short" head -c -1
damaged "with rows repeated" "forces.csv:52: time .* s does not follow .* s of the row before: the rows are out of order or repeated" awk '{ print } NR >= 41 && NR <= 50 { again[NR] = $0 } NR == 51 { for (k = 41; k <= 50; ++k) print again[k] }'
damaged "with every other row deleted" "forces.csv:3: time .* s is .* s after the row before, where the run wrote a row every 0.00099[0-9]* s: rows are missing" awk 'NR == 1 || NR % 2 == 0'
damaged "with a row deleted" "forces.csv:100: time .* s is 0.00199[0-9]* s after the row before, where the rows are 0.00099[0-9]* s apart: rows are missing" sed '100d'
damaged "with an empty line" "forces.csv:80: an empty line where a row should be" sed '80s/.*//'
damaged "with a value too large to analyse" "forces.csv: loads from .* N to 1e\+308 N are too large to analyse" awk -F, -v OFS=, 'NR == 200 { $3 = "1e308" } 1'
damaged "with a value that is not finite" "forces.csv:200: 'nan' is not a finite number" awk -F, -v OFS=, 'NR == 200 { $3 = "nan" } 1'
# a reference whose figures are not finite, negative or zero, or a range upside down, is refused
# with its file, line and key
for change in "s/^max_force_N = 247.06/max_force_N = nan/|:6: key 'measured.max_force_N': value is not finite" \
              "s/^mean_peak_force_N = 165.86/mean_peak_force_N = inf/|:7: key 'measured.mean_peak_force_N': value is not finite" \
              "s/^max_force_N = 247.06/max_force_N = 0/|:6: key 'measured.max_force_N': must be positive" \
              "s/^psd_peak_frequency_Hz = 1.0/psd_peak_frequency_Hz = -1/|:10: key 'measured.psd_peak_frequency_Hz': must not be negative" \
              "s/^peak_force_range_N = \[100.0, 200.0\]/peak_force_range_N = [200.0, 100.0]/|:8: key 'measured.peak_force_range_N': \[200, 100\] is not a range"; do
  sed -e "${change%%|*}" "$reference" > "$work-reference.toml"
  out=$("$icedem" analyze "$work" --reference "$work-reference.toml" 2>&1); rc=$?
  [ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q -- "reference.toml${change#*|}" ||
    fail "a reference changed by '${change%%|*}': exit $rc: $out"
done
rm -f "$work-reference.toml"
# a low-pass at or above the record's Nyquist frequency (about 500 Hz for rows every 1 ms) is refused
out=$("$icedem" analyze "$work" --set analysis.lowpass_frequency=600 2>&1); rc=$?
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q "key 'analysis.lowpass_frequency': 600 Hz is not below the record's Nyquist frequency, 50[0-9.]* Hz" ||
  fail "a low-pass above the Nyquist frequency: exit $rc: $out"
echo PASS
