# Sourced by the bad-input tests: `expect REGEX ARGS...` runs "$icedem" ARGS and counts a failure
# (in $failures) unless it exits with 2 and its stderr matches the extended regular expression.
failures=${failures:-0}
expect() {
  local regex=$1
  shift
  local err rc
  err=$("$icedem" "$@" 2>&1 >/dev/null)
  rc=$?
  if [ "$rc" -ne 2 ] || ! printf '%s' "$err" | grep -Eq -- "$regex"; then
    echo "FAIL: icedem $* -> exit $rc: $err (expected exit 2 and /$regex/)"
    failures=$((failures + 1))
  else
    echo "ok: $err"
  fi
}
