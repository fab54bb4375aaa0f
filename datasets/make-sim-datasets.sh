#!/usr/bin/env bash
# Generates gvgmap's small simulated datasets (rawlogs with their exact
# ground truth) from the shipped worlds, with the apps of a build:
#   datasets/make-sim-datasets.sh [OUT_DIR]      (default: datasets/sim)
# BIN=<build>/bin overrides where the apps are (default: build/bin).
#  - t_junction: gvgmap-sim along a fixed path, laser + odometry + the
#    pan-tilt camera (images in an external folder), 32 s simulated;
#  - loop, office, grid3x3: gvgmap-explore runs (laser only, seed 1): the rawlog the
#    robot recorded while it explored, until no path was left.
# Each folder gets the rawlog, ground_truth.json (the world's exact GVG,
# the true poses) and, with --build, gvgmap-build's map and gvgmap-eval's
# scores against the truth (eval.json, eval.png).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
bin="${BIN:-$root/build/bin}"
build=false
args=()
for a in "$@"; do
  if [ "$a" = "--build" ]; then build=true; else args+=("$a"); fi
done
out="${args[0]:-$here/sim}"
worlds="$root/share/gvgmap/worlds"
for app in gvgmap-sim gvgmap-explore gvgmap-build gvgmap-eval; do
  [ -x "$bin/$app" ] || { echo "make-sim-datasets: $bin/$app not found (build first: bash scripts/build.sh)" >&2; exit 1; }
done
mkdir -p "$out"

echo "[datasets] t_junction (gvgmap-sim, with camera) -> $out/t_junction" >&2
"$bin/gvgmap-sim" --quiet --world "$worlds/t_junction.yaml" \
  --waypoints "-8,0;0,0;0,8" --seed 1 --out "$out/t_junction"
rawlogs=("$out/t_junction/sim.rawlog")
for w in loop office grid3x3; do
  echo "[datasets] $w (gvgmap-explore, laser only) -> $out/$w" >&2
  # Exit code 2 = not complete within --max-time: still a dataset.
  "$bin/gvgmap-explore" --quiet --no-camera --world "$worlds/$w.yaml" \
    --seed 1 --max-time 900 --out "$out/$w" || [ $? -eq 2 ]
  rawlogs+=("$out/$w/explore.rawlog")
done

if $build; then
  for r in "${rawlogs[@]}"; do
    d="$(dirname "$r")"
    echo "[datasets] gvgmap-build + gvgmap-eval on $r" >&2
    "$bin/gvgmap-build" --quiet --input "$r" --out "$d/map"
    "$bin/gvgmap-eval" --map "$d/map/map.gvgmap" --gt "$d/ground_truth.json" \
      --json "$d/eval.json" --png "$d/eval.png" > /dev/null
  done
fi
echo "[datasets] done: ${rawlogs[*]}" >&2
