#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite
# (unit + integration + real-data evaluation; benchmarks are run on demand).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j2 --timeout 1200
