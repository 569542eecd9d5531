#!/usr/bin/env bash
# Builds orslam (scripts/setup.sh) and runs the demo: a simulated dynamic two-camera
# OR sequence through the whole pipeline, with the paper's Tables I and II beside
# our numbers. Idempotent: the simulated sequence is reused on later runs.
# Usage: scripts/demo.sh [extra `orslam demo` arguments, e.g. --frames 150]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/orslam demo --out out/demo "$@"
