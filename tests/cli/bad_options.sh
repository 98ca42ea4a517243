#!/usr/bin/env bash
# The command line's numeric options: NaN and infinity are refused by one rule for every
# floating-point option of every command, bounds are printed as a user writes them, and every
# message is one "icedem: error: ..." line (with a pointer to --help) and exit code 2. Nothing is
# run or written.
# usage: bad_options.sh ICEDEM SCENARIO WORKDIR
set -u
icedem=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0
source "$(dirname "$0")/expect_exit_2.sh"  # expect REGEX ARGS...

# NaN and infinity, as the option's value after a space or an equals sign
for v in nan NaN inf -inf infinity; do
  expect "^icedem: error: --duration: must be a positive number, not $v" run "$scenario" --out "$work/never" --duration="$v"
  # the ensemble once ran the scenario's own duration for --duration nan
  expect "^icedem: error: --duration: must be a positive number, not $v" ensemble "$scenario" --runs 2 --out "$work/never" --duration="$v"
  expect "^icedem: error: --start-time: must be a number from 0 to 8, not $v" bench --workload cone --start-time="$v" --steps 10
  expect "^icedem: error: --min-width: must be a number of 0 or more, not $v" calibrate sweep --out "$work/never" --min-width="$v"
  expect "^icedem: error: --sizes: must be a positive number, not $v" calibrate sweep --out "$work/never" --sizes="0.1,$v"
  expect "^icedem: error: --diameter-ratio: must be a finite number, not $v" calibrate bond-strength --flexural-strength "60 kPa" --diameter-ratio="$v"
  expect "^icedem: error: --weibull-modulus: must be a number of 0 or more, not $v" calibrate bond-strength --flexural-strength "60 kPa" --diameter-ratio 1 --weibull-modulus="$v"
  expect "^icedem: error: --size-dispersion: must be a number from 0 to 0.5, not $v" calibrate bond-strength --flexural-strength "60 kPa" --diameter-ratio 1 --size-dispersion="$v"
done
# a value that overflows a double is infinite too
expect "^icedem: error: --duration: must be a positive number, not 1e999" run "$scenario" --out "$work/never" --duration 1e999
# bounds as a user writes them (CLI11's own message printed the largest double, 309 digits)
expect "^icedem: error: --duration: must be a positive number, not 0$" run "$scenario" --out "$work/never" --duration 0
expect "^icedem: error: --duration: must be a positive number, not -1" ensemble "$scenario" --runs 2 --out "$work/never" --duration=-1
expect "^icedem: error: --seeds: 'a' is not a number" ensemble "$scenario" --seeds a --out "$work/never"
expect "^icedem: error: --seeds: must be a number of 0 or more, not -3" ensemble "$scenario" --seeds=-3 --out "$work/never"
expect "^icedem: error: --threads: Value 5000 not in range 0 to 1024" run "$scenario" --out "$work/never" --threads 5000
expect "^icedem: error: .*--runs" ensemble "$scenario" --runs x --out "$work/never"
# the help writes D/h as fractions: --ratios reads them (3/2 is read as 1.5 and refused as such)
expect "^icedem: error: option '--ratios': 1.5 is not a ratio D/h in \(0, 1\]" calibrate sweep --out "$work/never" --ratios 1,3/2
expect "^icedem: error: --ratios: '1/0' is not a number or a fraction such as 1/2" calibrate sweep --out "$work/never" --ratios 1/0
expect "^icedem: error: --ratios: 'a/2' is not a number or a fraction such as 1/2" calibrate sweep --out "$work/never" --ratios a/2
# the pointer to the help follows the message
out=$("$icedem" run "$scenario" --duration nan 2>&1 >/dev/null)
[ "$(printf '%s\n' "$out" | wc -l)" -eq 2 ] && printf '%s' "$out" | grep -q "^Run with --help" ||
  { echo "FAIL: not one message and the pointer to --help: $out"; failures=$((failures + 1)); }
[ ! -e "$work/never" ] || { echo "FAIL: a refused command wrote its folder"; failures=$((failures + 1)); }
[ "$failures" -eq 0 ] && echo PASS
exit "$failures"
