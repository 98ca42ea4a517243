#!/usr/bin/env bash
# An ensemble of the shortened HSVA test 1010 case (tools/hsva-short.sh), seeds 1..RUNS, into
# OUT_DIR for the validation targets; extra arguments go to `icedem ensemble` (e.g. --set ...).
# An interrupted ensemble continues where it stopped, and a completed one is kept (it took hours),
# but only if this build made it: an ensemble of another icedem version (which names its git
# revision) fails, so that it validates nothing it did not run; delete OUT_DIR to run it again,
# or set ICEDEM_KEEP_ENSEMBLES=1 to keep it knowingly (e.g. a build that changes no arithmetic).
# usage: hsva_ensemble.sh ICEDEM SOURCE_DIR OUT_DIR RUNS [ENSEMBLE_ARGS...]
set -eu
icedem=$1 src=$2 out=$3 runs=$4
shift 4
# shellcheck source=../../tools/hsva-short.sh
source "$src/tools/hsva-short.sh"
if [ -f "$out/ensemble.json" ]; then
  # every version that worked on it (icedem_versions; an older ensemble names one)
  made=$(python3 -c 'import json, sys; j = json.load(open(sys.argv[1]))
print(" ".join(j.get("icedem_versions", [j.get("icedem_version", "unknown")])))' \
    "$out/ensemble.json")
  this=$("$icedem" --version | sed 's/^icedem //')
  if [ "$made" != "$this" ] && [ "${ICEDEM_KEEP_ENSEMBLES:-0}" != 1 ]; then
    echo "$out was made by icedem $made; this build is $this: delete it to run it again with" \
      "this build, or set ICEDEM_KEEP_ENSEMBLES=1 to keep it" >&2
    exit 1
  fi
fi
if [ -f "$out/ensemble.json" ] && grep -q '"status": "completed"' "$out/ensemble.json"; then
  exit 0
fi
if [ -f "$out/ensemble.json" ]; then
  exec "$icedem" ensemble --resume --out "$out" --quiet
fi
exec "$icedem" ensemble "$src/scenarios/hsva-1010.toml" "${hsva_short[@]}" \
  --duration "$hsva_short_duration" --runs "$runs" --out "$out" --quiet "$@"
