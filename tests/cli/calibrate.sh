#!/usr/bin/env bash
# The bending test from the command line (`icedem run` of a three_point_bending scenario), a
# small `icedem calibrate sweep`, and `icedem calibrate bond-strength` with the built-in fit and
# with the sweep's: outputs, JSON, the arithmetic of Eq. 6, and bad input (exit 2).
# An ice run whose bond strength comes from ice.flexural_strength records it and resumes.
# usage: calibrate.sh ICEDEM SCENARIO PYTHON WORKDIR ICE_SCENARIO
#   (PYTHON: one with numpy and matplotlib; ICE_SCENARIO: a small ice-structure scenario with
#   `strength = ...` in its [bond] section and D = h)
set -u
icedem=$1 scenario=$2 python=$3 work=$4 ice=$5
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
json() { "$python" -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

# one bending test: two layers of 50 mm on a 0.6 m span
run="$work/bend"
"$icedem" run "$scenario" --out "$run" --quiet --set ice.particle_diameter=0.05 > "$work/run.txt" \
  || fail "run"
grep -q "sigma_f = .* MPa" "$work/run.txt" || fail "no result line: $(cat "$work/run.txt")"
for f in scenario.resolved.toml bending.csv bending.json breaks.csv snapshots.pvd; do
  [ -s "$run/$f" ] || fail "missing $f"
done
head -1 "$run/bending.csv" | grep -q '^time_s,platen_displacement_m,deflection_m,force_N,support_reactions_N,broken_bonds$' \
  || fail "bending.csv header"
[ "$(ls "$run/snapshots" | wc -l)" -ge 3 ] || fail "fewer than three snapshots"
[ "$(json "$run/bending.json" "d['failed']")" = True ] || fail "the beam did not fail"
# sigma_f = 3 F S / (2 b h^2) from the peak force; the largest force in bending.csv is the peak
"$python" - "$run" <<'PY' || fail "bending.json is inconsistent"
import csv, json, sys
d = json.load(open(sys.argv[1] + "/bending.json"))
sp = d["specimen"]
f = d["peak_force_N"]
s = 1.5 * f * sp["span_m"] / (sp["modelled_width_m"] * sp["modelled_thickness_m"] ** 2)
assert abs(s - d["flexural_strength_Pa"]) <= 1e-9 * s, (s, d["flexural_strength_Pa"])
forces = [float(r["force_N"]) for r in csv.DictReader(open(sys.argv[1] + "/bending.csv"))]
assert max(forces) == f or abs(max(forces) - f) <= 1e-6 * f, (max(forces), f)
assert d["beam_theory"]["slope_N_per_m"] > 0 and d["elastic_slope_N_per_m"] > 0
assert d["broken_bonds"] > 0 and d["stop_reason"] == "failed"
PY
# the folder is not overwritten without --force
out=$("$icedem" run "$scenario" --out "$run" --quiet 2>&1); rc=$?
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q -- "--force" || fail "rerun without --force: $rc $out"
"$icedem" check "$scenario" --set ice.particle_diameter=0.05 | grep -q "# model: 60 particles" \
  || fail "check"
out=$("$icedem" analyze "$run" 2>&1); rc=$?
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q "three-point bending" || fail "analyze of a bending run: $rc $out"

# a small sweep: two sizes, three ratios, in parallel, with its plot
sweep="$work/sweep"
"$icedem" calibrate sweep --out "$sweep" --sizes 0.1,0.2 --ratios 1,0.5,0.3333333333333333 \
  --jobs 2 --quiet --python "$python" > "$work/sweep.txt" || fail "sweep"
for f in sweep.csv sweep.md fit.json sweep.json sweep.png; do [ -s "$sweep/$f" ] || fail "sweep: missing $f"; done
[ "$(($(wc -l < "$sweep/sweep.csv") - 1))" -eq 6 ] || fail "sweep.csv has not six rows"
grep -q "a = .* MPa, b = .*, c = .* MPa" "$work/sweep.txt" || fail "no fit in the table"
[ -s "$sweep/cases/L0.100_D0.5000/scenario.resolved.toml" ] || fail "no resolved scenario per case"
"$python" - "$sweep" <<'PY' || fail "sweep.csv is inconsistent with fit.json"
import csv, json, math, sys
fit = json.load(open(sys.argv[1] + "/fit.json"))
rows = list(csv.DictReader(open(sys.argv[1] + "/sweep.csv")))
sse = 0.0
for r in rows:
    x = float(r["modelled_ratio"])
    model = fit["a_Pa"] * math.exp(-x / fit["b"]) + fit["c_Pa"]
    assert abs(model - float(r["fitted_Pa"])) <= 1e-4 * model
    sse += (float(r["flexural_strength_Pa"]) - model) ** 2
assert abs(math.sqrt(sse / len(rows)) - fit["rms_residual_Pa"]) <= 1e-3 * fit["rms_residual_Pa"] + 1e-6
# the same D/h gives the same strength at both sizes (to 1 %)
by = {}
for r in rows:
    by.setdefault(r["diameter_ratio"], []).append(float(r["flexural_strength_Pa"]))
for v in by.values():
    assert abs(v[0] / v[1] - 1) < 0.01, v
PY
out=$("$icedem" calibrate sweep --out "$sweep" --sizes 0.1 --ratios 1,0.5,0.25 --no-plot 2>&1); rc=$?
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q -- "--force" || fail "sweep into an existing folder: $rc"
touch "$work/sweep/mine.txt"
out=$("$icedem" calibrate sweep --out "$sweep" --force --sizes 0.1 --ratios 1,0.5,0.25 --no-plot 2>&1); rc=$?
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q "mine.txt" || fail "--force over a foreign file: $rc $out"
[ -s "$sweep/fit.json" ] || fail "the refused sweep removed the earlier one"

# bond strength: Eq. 6 with the built-in fit and with the sweep's
"$icedem" calibrate bond-strength --flexural-strength "60.6 kPa" --diameter-ratio 1 > "$work/b.json" \
  || fail "bond-strength"
"$python" - "$work/b.json" <<'PY' || fail "bond-strength arithmetic"
import json, math, sys
d = json.load(open(sys.argv[1]))
f = d["fit"]
fitted = f["a_Pa"] * math.exp(-1.0 / f["b"]) + f["c_Pa"]
assert abs(d["fitted_flexural_strength_Pa"] - fitted) <= 1e-9 * fitted
want = f["reference_bond_strength_Pa"] / fitted * 60.6e3
assert abs(d["bond_strength_Pa"] - want) <= 1e-9 * want, (d["bond_strength_Pa"], want)
assert d["flexural_strength_Pa"] == 60600 and d["diameter_ratio"] == 1
assert f["source"] == "the built-in fit data/calibration/fit.json"
assert f["packing"] == "square" and f["strength_distribution"] == "constant"
PY
# the built-in fit of the faithful sheet: random packing, size dispersion 0.2, Weibull m = 5
"$icedem" calibrate bond-strength --flexural-strength "60.6 kPa" --diameter-ratio 1 \
  --packing random --size-dispersion 0.2 --weibull-modulus 5 > "$work/b3.json" || fail "random"
grep -q '"source": "the built-in fit data/calibration/fit-random-weibull5.json"' "$work/b3.json" ||
  fail "the random sheet's fit was not used: $(cat "$work/b3.json")"
out=$("$icedem" calibrate bond-strength --flexural-strength "60.6 kPa" --diameter-ratio 1 \
  --packing random 2>&1); rc=$?
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q "no fit is built in for random packing" ||
  fail "a random sheet of equal discs has no built-in fit: $rc $out"
"$icedem" calibrate bond-strength --flexural-strength 60600 --diameter-ratio 0.5 --fit "$sweep/fit.json" \
  > "$work/b2.json" || fail "bond-strength --fit"
grep -q "\"source\": \"$sweep/fit.json\"" "$work/b2.json" || fail "the sweep's fit was not used"
for bad in "--flexural-strength '60.6 kN' --diameter-ratio 1" \
           "--flexural-strength -5 --diameter-ratio 1" \
           "--flexural-strength nan --diameter-ratio 1" \
           "--flexural-strength 6e4 --diameter-ratio 5" \
           "--flexural-strength 6e4 --diameter-ratio 1 --fit $work/run.txt" \
           "--flexural-strength 6e4"; do
  out=$(eval "\"$icedem\" calibrate bond-strength $bad" 2>&1); rc=$?
  [ "$rc" -eq 2 ] || fail "bond-strength $bad: exit $rc ($out)"
done
out=$("$icedem" calibrate bond-strength --flexural-strength "60.6 kN" --diameter-ratio 1 2>&1)
printf '%s' "$out" | grep -q "option '--flexural-strength'" || fail "the error does not name the option: $out"

# sweeps on one core and on two give the same fit (each test runs on one thread either way)
"$icedem" calibrate sweep --out "$work/one" --sizes 0.1 --ratios 1,0.5,0.3333333333333333 \
  --jobs 1 --quiet --no-plot > /dev/null || fail "sweep --jobs 1"
"$icedem" calibrate sweep --out "$work/two" --sizes 0.1 --ratios 1,0.5,0.3333333333333333 \
  --jobs 2 --quiet --no-plot > /dev/null || fail "sweep --jobs 2"
cmp -s "$work/one/fit.json" "$work/two/fit.json" || fail "the fit depends on --jobs"
# the sweep owns the specimen's size keys
out=$("$icedem" calibrate sweep --out "$work/x" --set ice.thickness=0.2 --no-plot 2>&1); rc=$?
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q "use --sizes" || fail "--set ice.thickness: $rc $out"
out=$("$icedem" calibrate sweep --out "$work/x" --ratios 1,0.5,0.5,0.25 --no-plot 2>&1); rc=$?
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q "two cases would be" || fail "a ratio twice: $rc $out"
[ ! -e "$work/x" ] || fail "a refused sweep wrote its folder"

# an ice run with the bond strength derived from ice.flexural_strength: recorded, and resumable
derived="$work/derived.toml"
sed -e '/^strength = /d' -e 's/^\[ice\]$/[ice]\nflexural_strength = "60.6 kPa"/' "$ice" > "$derived"
"$icedem" run "$derived" --out "$work/derived" --quiet --duration 0.05 \
  --set output.checkpoint_interval=0.01 > /dev/null || fail "run with ice.flexural_strength"
grep -q '^bond_strength_from = "ice.flexural_strength = 60600 Pa at D / h = 1' \
  "$work/derived/scenario.resolved.toml" || fail "the derivation is not recorded"
want=$(json "$work/b.json" "d['bond_strength_Pa']")
"$python" - "$work/derived/scenario.resolved.toml" "$want" <<'PY' || fail "the derived bond strength"
import sys, tomllib
t = tomllib.load(open(sys.argv[1], "rb"))
assert abs(t["bond"]["tensile_strength"] - float(sys.argv[2])) <= 1e-9 * float(sys.argv[2])
assert t["analysis"]["flexural_strength"] == 60600.0
PY
"$icedem" run --resume --out "$work/derived" --duration 0.08 --quiet > /dev/null \
  || fail "resume of a run with a derived bond strength"
echo PASS
