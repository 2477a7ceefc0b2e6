#!/usr/bin/env bash
# Sets up the machine, builds the release preset's `bsn` command and runs the
# main job: the simulated network, decoded by the host SDK, with a readable
# summary.
# Usage: tools/run-demo.sh [extra arguments for the demo]
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh >/dev/null
cmake --preset release >/dev/null
cmake --build --preset release --target bsn
exec ./build/release/tools/bsn sim lower-body-7 --seconds 30 "$@"
