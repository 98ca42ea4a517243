#!/usr/bin/env bash
# The main job: install dependencies, build, and run the HSVA ice-tank test 1010 case shortened to
# fit about 15 minutes of a 2-core machine (tools/hsva-short.sh: 3 m x 2.5 m sheet, 8 s) as a small
# ensemble of 3 realisations (seeds 1-3, all at once on the machine's cores), so that every
# statistic comes with its spread and 95 % confidence interval; then analyse the loads and write
# the HTML report (pooled peak distributions, statistics with their intervals beside the tank and
# ISO 19906, one run's top views).
# Results: hsva-1010-short-ensemble/ (report: hsva-1010-short-ensemble/report/index.html; each run
# a normal run folder run-001/ ...). RUNS and JOBS set the number of runs and how many run at once
# (e.g. RUNS=5 JOBS=2 bash tools/main-job.sh); extra arguments go to `icedem ensemble` (e.g. --set
# run.time_step_safety=0.25). The full case (8 m x 5 m, 20 s, about an hour on two cores):
# ./build/release/icedem run scenarios/hsva-1010.toml
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
bash tools/install-python.sh build/release  # import icedem (docs/python.md)
# shellcheck source=tools/hsva-short.sh
source tools/hsva-short.sh
out=hsva-1010-short-ensemble
./build/release/icedem ensemble scenarios/hsva-1010.toml --runs "${RUNS:-3}" --jobs "${JOBS:-3}" \
  "${hsva_short[@]}" \
  --duration "$hsva_short_duration" --out "$out" --force "$@"
./build/release/icedem report "$out" --force
