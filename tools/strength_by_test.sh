#!/usr/bin/env bash
# The sheet's flexural strength by test: an ensemble of each virtual test of scenarios/benchmarks/
# (the floating strip under an edge load and on a slope, the in-situ cantilever), analysed by
# tools/benchmark_strength.py beside the closed forms, with the table of means and 95 % intervals.
#   bash tools/strength_by_test.sh OUT [--runs N] [--jobs J] [--tests "edge slope cantilever"]
#                                  [--constant-bonds] [--set KEY=VALUE]...
# Each test goes into OUT/TEST (an `icedem ensemble` folder); OUT/table.md and OUT/results.json
# hold the results. --set applies to every test; --constant-bonds gives every bond the same
# strength (the scenarios' Weibull scatter removed; the bond strength then comes from the fit of
# identical bonds, their three-point fit), through copies of the scenarios in OUT/scenarios/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
icedem=${ICEDEM:-$root/build/release/icedem}
out=${1:?usage: strength_by_test.sh OUT [--runs N] [--jobs J] [--tests LIST] [--set KEY=VALUE]...}
shift
runs=8 jobs=2 tests="edge slope cantilever" sets=() constant=0
while [ $# -gt 0 ]; do
  case $1 in
    --runs) runs=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --tests) tests=$2; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    --constant-bonds) constant=1; shift ;;
    *) echo "strength_by_test.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
declare -A file=([edge]=strip-edge-load [slope]=strip-slope [cantilever]=cantilever)
mkdir -p "$out"
folders=()
for t in $tests; do
  [ -n "${file[$t]:-}" ] || { echo "strength_by_test.sh: unknown test '$t'" >&2; exit 2; }
  scenario=$root/scenarios/benchmarks/${file[$t]}.toml
  if [ "$constant" = 1 ]; then
    mkdir -p "$out/scenarios"
    sed -e 's/^strength_distribution = "weibull"/strength_distribution = "constant"/' \
        -e '/^weibull_modulus = /d' -e '/^calibration = /d' "$scenario" > "$out/scenarios/${file[$t]}.toml"
    scenario=$out/scenarios/${file[$t]}.toml
  fi
  "$icedem" ensemble "$scenario" --runs "$runs" --jobs "$jobs" \
    --out "$out/$t" --quiet "${sets[@]}"
  folders+=("$out/$t"/run-*)
done
# the table's intervals come from the icedem module of the same build (its C++ statistics)
PYTHONPATH="$(dirname "$icedem")/python${PYTHONPATH:+:$PYTHONPATH}" \
  python3 "$root/tools/benchmark_strength.py" "${folders[@]}" --json "$out/results.json" \
    --table "$out/table.md"
