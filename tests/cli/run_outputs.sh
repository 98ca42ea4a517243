#!/usr/bin/env bash
# `icedem run` writes every output, the resolved scenario reads back to itself, the snapshot series
# opens with VTK's own reader, and the same inputs give the same outputs on 1 and 2 threads.
# usage: run_outputs.sh ICEDEM SCENARIO WORKDIR PYTHON READ_VTP
set -u
icedem=$1 scenario=$2 work=$3 python=$4 read_vtp=$5
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
"$icedem" run "$scenario" --out "$work/a" --threads 1 --quiet || fail "run"
for f in scenario.resolved.toml forces.csv breaks.csv summary.json snapshots.pvd checkpoint.bin \
         snapshots/snapshot_000000.vtp; do
  [ -s "$work/a/$f" ] || fail "missing $f"
done
head -1 "$work/a/forces.csv" | grep -q '^time_s,cone_ice_load_N,cone_ice_load_mean_N,cone_ice_load_max_N,cone_Fx_N,cone_Fy_N,cone_Fz_N,cone_Mx_Nm,cone_My_Nm,cone_Mz_Nm,cone_contacts,broken_bonds$' ||
  fail "forces.csv header: $(head -1 "$work/a/forces.csv")"
head -1 "$work/a/breaks.csv" | grep -q '^time_s,step,bond,particle_i,particle_j,mode,' || fail "breaks.csv header"
[ "$(wc -l < "$work/a/breaks.csv")" -gt 1 ] || fail "no bond broke"
grep -q '"status": "completed"' "$work/a/summary.json" || fail "summary status"
grep -q '"seed": 1' "$work/a/summary.json" || fail "summary seed"
grep -q '"simd_lanes": [248]' "$work/a/summary.json" || fail "summary simd_lanes"
version=$("$icedem" --version | sed 's/^icedem //')
grep -qF "icedem_version = \"$version\"" "$work/a/scenario.resolved.toml" ||
  fail "version $version not recorded in the resolved scenario"
grep -qF "\"icedem_version\": \"$version\"" "$work/a/summary.json" ||
  fail "version $version not recorded in summary.json"
# the resolved scenario reads back to the same resolved scenario
"$icedem" check "$work/a/scenario.resolved.toml" > "$work/check.txt" || fail "check of the resolved file"
grep -v '^#' "$work/check.txt" | grep -v '^scenario = ' > "$work/check-values.txt"
grep -v '^#' "$work/a/scenario.resolved.toml" | grep -v '^scenario = ' > "$work/resolved-values.txt"
cmp "$work/check-values.txt" "$work/resolved-values.txt" || fail "the resolved scenario does not read back to itself"
# ParaView's format: every snapshot of the series opens with VTK's XML reader
"$python" "$read_vtp" --check-series "$work/a/snapshots.pvd" || fail "VTK could not read the snapshot series"
# reproducible: same inputs, same outputs, whatever the thread count
"$icedem" run "$scenario" --out "$work/b" --threads 2 --quiet || fail "run on 2 threads"
for f in forces.csv breaks.csv snapshots/snapshot_000003.vtp; do
  cmp "$work/a/$f" "$work/b/$f" || fail "$f differs between 1 and 2 threads"
done
grep -q '^threads = 2$' "$work/b/scenario.resolved.toml" || fail "--threads not recorded"
# --profile times the stages of the step and the output, and changes no result
"$icedem" run "$scenario" --out "$work/p" --threads 2 --quiet --profile > "$work/profile.txt" ||
  fail "--profile"
cmp "$work/b/forces.csv" "$work/p/forces.csv" || fail "--profile changed forces.csv"
grep -q '^bonds ' "$work/profile.txt" && grep -q '^output ' "$work/profile.txt" ||
  fail "--profile printed no table: $(cat "$work/profile.txt")"
"$python" - "$work/p/summary.json" <<'PY' || fail "the profile in summary.json"
import json, sys
summary = json.load(open(sys.argv[1]))
p = summary["profile"]
stages = p["stages"]
assert sorted(stages) == sorted(["integration", "neighbors", "bonds", "contacts", "gather", "structures",
                               "water", "output"]), list(stages)
assert abs(sum(s["seconds"] for s in stages.values()) - p["seconds"]) <= 1e-9 * p["seconds"]
assert all(s["seconds"] >= 0 for s in stages.values())
assert p["steps"] == summary["steps"] and p["particles"] == summary["particles"]
m = summary["memory"]  # in every summary: bytes by store, per particle and per bond, the peak
assert m["bytes_per_particle"] >= 221 and m["bytes_per_bond"] >= 181, m
assert m["total_bytes"] == sum(m[k + "_bytes"] for k in ("particles", "bonds", "neighbors",
                                                          "structures", "other")), m
assert m["peak_resident_bytes"] >= m["total_bytes"], m
PY
grep -q '^memory: [0-9]* bytes per particle' "$work/profile.txt" ||
  fail "--profile printed no memory line: $(cat "$work/profile.txt")"
grep -q '"profile"' "$work/b/summary.json" && fail "a run without --profile has a profile"
diff <(grep -v '^threads = ' "$work/a/scenario.resolved.toml") \
     <(grep -v '^threads = ' "$work/b/scenario.resolved.toml") || fail "resolved scenarios differ"
# --force replaces a previous run's output
"$icedem" run "$scenario" --out "$work/b" --force --quiet --duration 0.01 || fail "--force"
[ ! -e "$work/b/snapshots/snapshot_000003.vtp" ] || fail "--force left a stale snapshot behind"
# --resume --duration extends a finished run: the same rows as a run that long from the start,
# plus the row written at the old end, which splits the output interval it falls in: the two
# rows' impulses (interval mean x interval) add up to that of the long run's one row
"$icedem" run "$scenario" --out "$work/short" --duration 0.1 --quiet || fail "short run"
"$icedem" run --resume --out "$work/short" --duration 0.2 --quiet || fail "extension"
"$icedem" run "$scenario" --out "$work/long" --duration 0.2 --quiet || fail "long run"
grep -q '^duration = 0.2$' "$work/short/scenario.resolved.toml" || fail "extension not recorded"
extra=$(diff "$work/long/forces.csv" "$work/short/forces.csv" | grep -c '^>')
missing=$(diff "$work/long/forces.csv" "$work/short/forces.csv" | grep -c '^<')
[ "$missing" -le 1 ] && [ "$extra" -le $((missing + 1)) ] ||
  fail "extended run: $missing rows missing, $extra extra"
python3 - "$work/long/forces.csv" "$work/short/forces.csv" <<'PY' || fail "extended run: the split interval's impulse differs"
import csv, sys
def rows(path):
    return [(float(r["time_s"]), float(r["cone_ice_load_mean_N"])) for r in csv.DictReader(open(path))]
def impulse(rs):
    return sum(m * (t - rs[k - 1][0]) for k, (t, m) in enumerate(rs) if k > 0)
long, short = rows(sys.argv[1]), rows(sys.argv[2])
scale = sum(abs(m) for _, m in long) * 1e-6 + 1e-12
assert abs(impulse(long) - impulse(short)) <= scale, (impulse(long), impulse(short), scale)
PY
cmp "$work/long/breaks.csv" "$work/short/breaks.csv" || fail "extended run: breaks.csv differs"
echo PASS
