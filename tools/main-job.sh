#!/usr/bin/env bash
# The main job: install dependencies, build, run the HSVA ice-tank test 1010 case shortened to fit
# about 15 minutes of a 2-core machine (tools/hsva-short.sh: 3 m x 2.5 m sheet, 8 s), analyse the
# ice load and write the HTML report.
# Results: hsva-1010-short-out/ (report: hsva-1010-short-out/report/index.html). Extra arguments
# go to `icedem run` (e.g. --threads 4). The full case (8 m x 5 m, 20 s, about 2.3 hours on two
# cores): ./build/release/icedem run scenarios/hsva-1010.toml
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
bash tools/install-python.sh build/release  # import icedem (docs/python.md)
# shellcheck source=tools/hsva-short.sh
source tools/hsva-short.sh
out=hsva-1010-short-out
./build/release/icedem run scenarios/hsva-1010.toml "${hsva_short[@]}" \
  --duration "$hsva_short_duration" --out "$out" --force "$@"
./build/release/icedem report "$out" --force
