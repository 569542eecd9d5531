#!/usr/bin/env bash
# Sets up (packages, build) and runs the whole test suite with CTest.
# Usage: scripts/test.sh [extra ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir build --output-on-failure --timeout 900 "$@"
