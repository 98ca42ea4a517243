#!/usr/bin/env bash
# An ensemble of the shortened HSVA test 1010 case (tools/hsva-short.sh), seeds 1..RUNS, into
# OUT_DIR for the validation targets; extra arguments go to `icedem ensemble` (e.g. --set ...).
# An interrupted ensemble continues where it stopped, and a completed one is kept (it took hours):
# delete OUT_DIR after a change of the code or the case.
# usage: hsva_ensemble.sh ICEDEM SOURCE_DIR OUT_DIR RUNS [ENSEMBLE_ARGS...]
set -eu
icedem=$1 src=$2 out=$3 runs=$4
shift 4
# shellcheck source=../../tools/hsva-short.sh
source "$src/tools/hsva-short.sh"
if [ -f "$out/ensemble.json" ] && grep -q '"status": "completed"' "$out/ensemble.json"; then
  exit 0
fi
if [ -f "$out/ensemble.json" ]; then
  exec "$icedem" ensemble --resume --out "$out" --quiet
fi
exec "$icedem" ensemble "$src/scenarios/hsva-1010.toml" "${hsva_short[@]}" \
  --duration "$hsva_short_duration" --runs "$runs" --out "$out" --quiet "$@"
