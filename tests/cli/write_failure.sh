#!/usr/bin/env bash
# A write that fails (here the file size limit, `ulimit -f`, with SIGXFSZ ignored: the writes fail
# with EFBIG as on a full disk with ENOSPC) stops the run with exit code 1, an error of the
# machine, and one message naming the file it could not write: forces.csv is not cut without a
# word, and a checkpoint that cannot be written leaves neither a part of itself nor its
# temporary file.
# usage: write_failure.sh ICEDEM SCENARIO WORKDIR
set -u
icedem=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
limited() {  # limited KIB ARGS...: icedem ARGS with files limited to KIB KiB
  local kib=$1
  shift
  (trap '' XFSZ; ulimit -f "$kib"; exec "$icedem" "$@")
}
# the records: forces.csv passes 8 KiB long before the run ends (no checkpoint on the way)
limited 8 run "$scenario" --out "$work/records" --quiet --set output.checkpoint_interval=0 \
  --set output.snapshot_interval=0 2> "$work/records.err"
rc=$?
[ "$rc" -eq 1 ] || fail "a record that cannot be written: exit code $rc, expected 1 ($(cat "$work/records.err"))"
grep -q "^icedem: error: cannot write .*records/forces.csv: File too large$" "$work/records.err" ||
  fail "the record is not named: $(cat "$work/records.err")"
[ "$(wc -l < "$work/records.err")" -eq 1 ] || fail "more than one message: $(cat "$work/records.err")"
# the checkpoint (about 180 KiB) does not fit in 100 KiB; the records do
limited 100 run "$scenario" --out "$work/checkpoint" --quiet --set output.snapshot_interval=0 \
  2> "$work/checkpoint.err"
rc=$?
[ "$rc" -eq 1 ] || fail "a checkpoint that cannot be written: exit code $rc, expected 1 ($(cat "$work/checkpoint.err"))"
grep -q "^icedem: error: cannot write .*checkpoint/checkpoint.bin: write error on .*checkpoint.bin.tmp: File too large$" \
  "$work/checkpoint.err" || fail "the checkpoint is not named: $(cat "$work/checkpoint.err")"
[ ! -e "$work/checkpoint/checkpoint.bin" ] && [ ! -e "$work/checkpoint/checkpoint.bin.tmp" ] ||
  fail "a checkpoint that could not be written left a file: $(ls "$work/checkpoint")"
echo PASS
