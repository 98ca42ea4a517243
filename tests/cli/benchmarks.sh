#!/usr/bin/env bash
# The virtual tests of scenarios/benchmarks/: bad input gets file, line, key and exit 2; each test
# (at D = h, seed 1, the strips 1.5 m long, 6.5 s) gives the strength it gave when it was measured
# (docs/journal/validation-journal.md, "Strength by test"), within 10 %, so that a change of the
# sheet's strength is caught; the analysis refuses what is not a benchmark.
# usage: benchmarks.sh ICEDEM PYTHON SOURCE_DIR WORKDIR [TEST...]   (TEST: bad_input edge slope cantilever)
set -u
icedem=$1 python=$2 src=$3 work=$4
shift 4
tests=${*:-bad_input edge slope cantilever}
bench=$src/scenarios/benchmarks
tool=$src/tools/benchmark_strength.py
rm -rf "$work" && mkdir -p "$work"
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
source "$(dirname "$0")/expect_exit_2.sh"  # expect REGEX ARGS...
# within NAME VALUE LOW HIGH
within() {
  if "$python" -c "import sys; v = float('$2'); sys.exit(0 if $3 <= v <= $4 else 1)"; then
    echo "ok: $1 = $2 in [$3, $4]"
  else
    fail "$1 = $2, outside [$3, $4]"
  fi
}
value() { "$python" -c "import json, sys; print(json.load(open('$1'))['$2'])"; }

for t in $tests; do
  case $t in
    bad_input)
      expect "^icedem: error: --set ice.cantilever_length=1.4: key 'ice.cantilever_length': 1.4 m leaves no root" \
        check "$bench/cantilever.toml" --set ice.length=1.4 --set ice.cantilever_length=1.4
      sed -e 's/^cantilever_length = 0.3203 .*/cantilever_length = 1.5/' "$bench/cantilever.toml" \
        > "$work/long.toml"
      expect "long.toml:24: key 'ice.cantilever_length': 1.5 m leaves no root: the beam must be shorter than the sheet" \
        check "$work/long.toml"
      sed -e '/^cantilever_width = /d' "$bench/cantilever.toml" > "$work/nowidth.toml"
      expect "nowidth.toml:24: key 'ice.cantilever_length': a cantilever beam needs ice.cantilever_width too" \
        check "$work/nowidth.toml"
      expect "key 'ice.cantilever_width': 0.99 m is not narrower than the sheet" \
        check "$bench/cantilever.toml" --set ice.cantilever_width=0.99
      sed -e 's/^position = \[0.016, 0.0, 0.0245\]/position = [0.5, 0.0, 0.0245]/' \
        "$bench/cantilever.toml" > "$work/miss.toml"
      expect "miss.toml:[0-9]+: key 'structure.position': the rod misses the cantilever beam: its axis lies at x = 0.5 m" \
        check "$work/miss.toml"
      expect "key 'boundary.x_min': the cantilever beam's tip is the x_min edge: it must be \"free\"" \
        check "$bench/cantilever.toml" --set boundary.x_min=roller
      expect "key 'structure.axis': must not be the zero vector" \
        check "$bench/strip-edge-load.toml" --set 'structure.axis=[0, 0, 0]'
      sed -e '/^position = /d' "$bench/strip-edge-load.toml" > "$work/noposition.toml"
      expect "noposition.toml: key 'structure.position': missing required value" \
        check "$work/noposition.toml"
      expect "key 'ice.calibration': no fit named 'nope.json' is built in \\(built in: fit.json, .*fit-random-weibull5-cantilever.json\\)" \
        check "$src/scenarios/hsva-1010.toml" --set 'ice.calibration="built-in:nope.json"'
      expect "key 'structure.diameter': must be positive, found -1" \
        check "$bench/strip-edge-load.toml" --set structure.diameter=-1
      # the analysis: a slope outside 5-85 degrees, a folder that is no run
      mkdir -p "$work/empty"
      err=$("$python" "$tool" "$work/empty" 2>&1 >/dev/null)
      [ $? -eq 2 ] && printf '%s' "$err" | grep -q "no scenario.resolved.toml" &&
        echo "ok: $err" || fail "benchmark_strength.py of an empty folder: $err"
      "$icedem" run "$bench/strip-slope.toml" --out "$work/steep" --quiet \
        --set 'structure.normal=[0.9998, 0, 0.0175]' --set structure.position=[-0.1,0,0] \
        --set run.duration=0.01 >/dev/null 2>&1 || fail "the 89 degree slope's short run"
      err=$("$python" "$tool" "$work/steep" 2>&1 >/dev/null)
      [ $? -eq 2 ] && printf '%s' "$err" | grep -q "key 'structure.normal': the slope is 89" &&
        echo "ok: $err" || fail "benchmark_strength.py of an 89 degree slope: $err"
      ;;
    edge | slope | cantilever)
      case $t in
        # measured with the cantilever calibration, 2026-12-24 (first break, peak [Pa]); the
        # peaks come 4.3-4.9 s into the runs
        edge) scenario=strip-edge-load; geometry=(--set ice.length=1.5); first=33086; peak=37419 ;;
        slope) scenario=strip-slope; geometry=(--set ice.length=1.5); first=32428; peak=34788 ;;
        cantilever) scenario=cantilever; geometry=(); first=53996; peak=55122 ;;
      esac
      "$icedem" run "$bench/$scenario.toml" --out "$work/$t" --quiet --set run.seed=1 \
        --set output.snapshot_interval=0 --set run.duration=6.5 "${geometry[@]}" >/dev/null ||
        { fail "icedem run $scenario"; continue; }
      "$python" "$tool" "$work/$t" || { fail "benchmark_strength.py $t"; continue; }
      # a fracture's last bits depend on the build's instruction set (fused multiply-adds), and
      # the sequence of breaks with them: 10 % around the measured values (a change of the
      # sheet's strength by the calibration's 1.4 x is far outside)
      for key in first peak; do
        want=${!key}
        got=$(value "$work/$t/benchmark.json" "${key/first/first_break}_sigma_Pa")
        within "$t $key sigma_f [Pa]" "$got" "$(( want * 9 / 10 ))" "$(( want * 11 / 10 ))"
      done
      ;;
    *) fail "unknown test '$t'" ;;
  esac
done
[ "$failures" -eq 0 ] && echo PASS || echo "$failures failure(s)"
