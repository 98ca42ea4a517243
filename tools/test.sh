#!/usr/bin/env bash
# Install dependencies, build with assertions enabled and run the default test suite, then the same
# suite under AddressSanitizer + UndefinedBehaviorSanitizer. The slow validation tests are run
# separately: ctest --preset slow (after a release build).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset release-assert >/dev/null
cmake --build --preset release-assert
ctest --preset release-assert -j 2
cmake --preset asan >/dev/null
cmake --build --preset asan
ctest --preset asan -j 2
