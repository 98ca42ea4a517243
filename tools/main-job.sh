#!/usr/bin/env bash
# The main job: install dependencies, build, and run the demonstration case
# (a bonded ice sheet broken by a 60 degree cone moving at 0.2 m/s). Results go to demo-out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
./build/release/icedem demo --out demo-out --force "$@"
