#!/usr/bin/env bash
# Sets up the machine, builds the test suite and runs every test, under
# AddressSanitizer + UndefinedBehaviorSanitizer (clang, the asan-fuzz
# preset: a memory error or undefined behaviour anywhere fails its test).
# The same build holds the fuzz targets (tools/run-fuzz.sh).
# Usage: tools/run-tests.sh [extra ctest arguments]   (as root on Debian 12)
# A plain optimised run instead: cmake --preset release &&
#   cmake --build --preset release && ctest --preset release -j2
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
exec bash tools/run-asan-tests.sh "$@"
