#!/usr/bin/env bash
# Installs what is missing, builds, and maps MRPT's real SENA corridor loop.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
out=out/sena
./build/bin/gvgmap-build \
  --input "/usr/share/mrpt/datasets/2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog" \
  --out "$out"
echo "[gvgmap] outputs in $(pwd)/$out: map.gvgmap map.json map.graph map.3Dscene map.png annotated.rawlog report.json"
