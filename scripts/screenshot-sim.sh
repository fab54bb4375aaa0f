#!/usr/bin/env bash
# Takes docs/screenshots/rawlogviewer-sim.png: stock RawLogViewer (no
# plugin needed) on a gvgmap-sim rawlog, its first camera image selected,
# on a virtual X display. Needs xvfb, openbox, xdotool, imagemagick (see
# scripts/screenshots.sh, whose pixel positions it shares).
# Usage: scripts/screenshot-sim.sh SIM_OUT_DIR [SHOT.png]
set -euo pipefail
out=$(cd "$1" && pwd)
shot=${2:-$(cd "$(dirname "$0")/.." && pwd)/docs/screenshots/rawlogviewer-sim.png}
dnum=${SHOT_DISPLAY:-78}
Xvfb ":$dnum" -screen 0 1600x1000x24 >/dev/null 2>&1 &
xpid=$!
trap 'kill $(jobs -p) 2>/dev/null || true' EXIT
export DISPLAY=":$dnum"
for _ in $(seq 50); do xwininfo -root >/dev/null 2>&1 && break; sleep 0.2; done
openbox >/dev/null 2>&1 &
sleep 1
# MRPT 2.5.8 finds sim_Images/ only when the rawlog is given by a relative
# path (CRawlog::detectImagesDirectory drops the folder's trailing slash).
(cd "$out" && exec RawLogViewer sim.rawlog >/dev/null 2>&1) &
main=""
for _ in $(seq 240); do
	main=$(xdotool search --name "RawlogViewer - Part of the MRPT project" 2>/dev/null | head -1 || true)
	[[ -n $main ]] && break
	sleep 0.25
done
[[ -n $main ]] || { echo "RawLogViewer did not open" >&2; exit 1; }
sleep 2
tip=$(xdotool search --name "Tip of the Day" 2>/dev/null | head -1 || true)
if [[ -n $tip ]]; then xdotool windowactivate --sync "$tip" || true; xdotool key Escape; sleep 1; fi
xdotool windowsize "$main" 1600 981 || true
xdotool windowmove "$main" 0 0 || true
sleep 1
# Rows: 0 = root, then one per observation: odometry, scan, image, ...
xdotool mousemove 300 $((116 + 3 * 17 + 8)) click 1
sleep 2
xdotool mousemove 1590 990
sleep 0.5
import -window root "$shot"
echo "[screenshot-sim] $shot"
