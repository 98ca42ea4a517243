#!/usr/bin/env bash
# A run stopped by SIGINT, by SIGTERM, or killed outright (then continued from its last periodic
# checkpoint) and resumed gives forces.csv and breaks.csv identical, byte for byte, to an
# uninterrupted run.
# usage: resume_identity.sh ICEDEM SCENARIO WORKDIR [RUN OPTIONS...] (e.g. --set KEY=VALUE: the
# resume reads them back from the resolved scenario)
set -u
icedem=$1 scenario=$2 work=$3
shift 3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
opts=(--duration 1.2 --set output.checkpoint_interval=0.1 --quiet "$@")

"$icedem" run "$scenario" --out "$work/whole" "${opts[@]}" || fail "uninterrupted run"
total=$(wc -l < "$work/whole/forces.csv")

# waits until the run has written more than $2 rows, then sends signal $3
stop_after() {
  local dir=$1 rows=$2 sig=$3 pid=$4
  for _ in $(seq 1 600); do
    if [ -f "$dir/forces.csv" ] && [ "$(wc -l < "$dir/forces.csv")" -gt "$rows" ] &&
       { [ "$sig" != KILL ] || [ -f "$dir/checkpoint.bin" ]; }; then
      kill -s "$sig" "$pid"
      return 0
    fi
    sleep 0.05
  done
  return 1
}

for sig in INT TERM KILL; do
  dir="$work/$sig"
  "$icedem" run "$scenario" --out "$dir" "${opts[@]}" &
  pid=$!
  stop_after "$dir" 150 "$sig" "$pid" || fail "$sig: the run never got going"
  wait "$pid"
  rc=$?
  case $sig in
    INT) want=130 ;;
    TERM) want=143 ;;
    KILL) want=137 ;;
  esac
  [ "$rc" -eq "$want" ] || fail "$sig: exit code $rc, expected $want"
  rows=$(wc -l < "$dir/forces.csv")
  [ "$rows" -lt "$total" ] || fail "$sig: the run had finished before the signal ($rows rows)"
  if [ "$sig" != KILL ]; then
    grep -q '"status": "interrupted"' "$dir/summary.json" || fail "$sig: summary not 'interrupted'"
  fi
  "$icedem" run --resume --out "$dir" --quiet || fail "$sig: resume"
  cmp "$work/whole/forces.csv" "$dir/forces.csv" || fail "$sig: forces.csv differs"
  cmp "$work/whole/breaks.csv" "$dir/breaks.csv" || fail "$sig: breaks.csv differs"
  grep -q '"status": "completed"' "$dir/summary.json" || fail "$sig: summary not 'completed'"
  echo "$sig: stopped after $rows of $total rows, resumed: identical"
done
[ "$(wc -l < "$work/whole/breaks.csv")" -gt 1 ] || fail "no bond broke: the test proves too little"
echo "PASS"
