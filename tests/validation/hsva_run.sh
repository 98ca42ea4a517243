#!/usr/bin/env bash
# Runs the shortened HSVA test 1010 case (tools/hsva-short.sh) into OUT_DIR for the slow
# validation tests; extra arguments go to `icedem run`.
# usage: hsva_run.sh ICEDEM SOURCE_DIR OUT_DIR [RUN_ARGS...]
set -eu
icedem=$1 src=$2 out=$3
shift 3
# shellcheck source=../../tools/hsva-short.sh
source "$src/tools/hsva-short.sh"
rm -rf "$out"
"$icedem" run "$src/scenarios/hsva-1010.toml" "${hsva_short[@]}" --duration "$hsva_short_duration" \
  --out "$out" --quiet "$@"
