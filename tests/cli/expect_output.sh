#!/usr/bin/env bash
# expect_output.sh [--exit N] REGEX COMMAND [ARGS...]: runs COMMAND, shows its output, and passes
# only when it exits with N (default 0) AND its output (stdout and stderr together) matches the
# extended regular expression REGEX, matched across lines (grep -Ez). CTest's
# PASS_REGULAR_EXPRESSION alone ignores the exit code; this checks both.
want=0
if [ "$1" = "--exit" ]; then want=$2; shift 2; fi
regex=$1
shift
out=$("$@" 2>&1)
rc=$?
printf '%s\n' "$out"
if [ "$rc" -ne "$want" ]; then
  echo "FAIL: exit code $rc, expected $want"
  exit 1
fi
if ! printf '%s' "$out" | grep -Ezq -- "$regex"; then
  echo "FAIL: the output does not match /$regex/"
  exit 1
fi
