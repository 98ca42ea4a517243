#!/usr/bin/env bash
# A completed run extended with --resume --duration and stopped on its way (SIGINT, or SIGKILL)
# never shows the status and the analysis of its shorter self beside its longer records: from the
# moment it goes on, summary.json says "running" and the analysis files are gone; stopped by
# SIGINT it says "interrupted". Resumed again it completes with its analysis.
# usage: resume_extension.sh ICEDEM SCENARIO WORKDIR
set -u
icedem=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
status() { python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["status"])' "$1/summary.json"; }
analysis_files=(analysis.json peaks.csv psd.csv load.csv breaking.csv)

for sig in INT KILL; do
  dir="$work/$sig"
  "$icedem" run "$scenario" --out "$dir" --duration 0.2 --set output.checkpoint_interval=0.05 \
    --quiet || fail "$sig: the first run"
  [ "$(status "$dir")" = completed ] && [ -s "$dir/analysis.json" ] || fail "$sig: first run's results"
  rows=$(wc -l < "$dir/forces.csv")
  "$icedem" run --resume --out "$dir" --duration 1 --quiet &
  pid=$!
  for _ in $(seq 1 600); do
    [ "$(wc -l < "$dir/forces.csv")" -gt $((rows + 100)) ] && break
    sleep 0.05
  done
  kill -s "$sig" "$pid"
  wait "$pid"
  rc=$?
  [ "$rc" -ne 0 ] || fail "$sig: the extension ran to its end before the signal"
  case $sig in
    INT) want=interrupted ;;
    KILL) want=running ;;
  esac
  [ "$(status "$dir")" = "$want" ] || fail "$sig: summary.json says $(status "$dir"), expected $want"
  grep -Eq '^duration = 1(\.0)?$' "$dir/scenario.resolved.toml" || fail "$sig: the new duration is not resolved"
  for f in "${analysis_files[@]}"; do
    [ ! -e "$dir/$f" ] || fail "$sig: $f of the shorter run is left beside the longer records"
  done
  # resumed again, it completes with its analysis
  "$icedem" run --resume --out "$dir" --quiet > /dev/null || fail "$sig: the second resume"
  [ "$(status "$dir")" = completed ] || fail "$sig: not completed after the second resume"
  for f in "${analysis_files[@]}"; do [ -s "$dir/$f" ] || fail "$sig: no $f after completing"; done
  echo "$sig: the extension stopped as '$want' without the old analysis, then completed"
done
echo PASS
