#!/usr/bin/env bash
# Sets up (scripts/setup.sh) and runs the whole test suite with ctest.
# Extra arguments go to ctest, e.g. scripts/test.sh -R icr
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir build --output-on-failure -j "${SKIDVIO_JOBS:-$(nproc)}" "$@"
