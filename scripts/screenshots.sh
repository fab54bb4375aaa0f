#!/usr/bin/env bash
# Re-takes the README screenshots of gvgmap's outputs in MRPT's own GUIs,
# on a virtual X display (Xvfb + openbox), driven with xdotool:
#
#   rawlogviewer.png             RawLogViewer with libgvgmap-plugin.so loaded,
#                                one CObservationGvgScanFeatures selected
#   rawlogviewer-meetpoint.png   same, the first CObservationGvgMeetPoint
#   sceneviewer3d.png            SceneViewer3D on map.3Dscene, zoomed and
#                                panned onto the GVG
#   sceneviewer3d-overview.png   SceneViewer3D with the camera stored in
#                                map.3Dscene (what opening the file shows)
#
# Usage:
#   ./build/bin/gvgmap-build -q -i "/usr/share/mrpt/datasets/2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog" -o /tmp/shots/sena
#   scripts/screenshots.sh /tmp/shots/sena [SHOT_DIR]
#
# OUT_DIR is a gvgmap-build output folder (annotated.rawlog, map.3Dscene,
# report.json). SHOT_DIR defaults to docs/screenshots of this repository.
# Environment (all optional):
#   GVGMAP_PLUGIN    plugin to load (default build/lib/libgvgmap-plugin.so)
#   SHOT_DISPLAY     X display number to use (default 77; must be free)
#   FEATURES_NODE    RawLogViewer tree row (0 = root) of the scan-features
#                    entry to show; default: chosen from the rawlog, see below
#   MEETPOINT_NODE   tree row of the meet-point entry (default: the first one)
# The pixel positions below are for a 1600x1000 screen with openbox and
# Debian bookworm's MRPT 2.5.8 / wxWidgets 3.2 GTK3 default theme.
set -euo pipefail

if [[ $# -lt 1 || $# -gt 2 ]]; then
	echo "usage: $0 GVGMAP_BUILD_OUT_DIR [SHOT_DIR]" >&2
	exit 2
fi
root=$(cd "$(dirname "$0")/.." && pwd)
out=$(cd "$1" && pwd)
shots=${2:-$root/docs/screenshots}
plugin=${GVGMAP_PLUGIN:-$root/build/lib/libgvgmap-plugin.so}
dnum=${SHOT_DISPLAY:-77}
rawlog=$out/annotated.rawlog
scene=$out/map.3Dscene
for f in "$rawlog" "$scene" "$out/report.json" "$plugin"; do
	[[ -f $f ]] || { echo "[screenshots] missing $f" >&2; exit 1; }
done
mkdir -p "$shots"
shots=$(cd "$shots" && pwd)

# --- tools -------------------------------------------------------------
need=()
command -v Xvfb >/dev/null || need+=(xvfb)
command -v import >/dev/null || need+=(imagemagick)
command -v xwininfo >/dev/null || need+=(x11-utils)
command -v xdotool >/dev/null || need+=(xdotool)
command -v openbox >/dev/null || need+=(openbox)
command -v RawLogViewer >/dev/null || need+=(mrpt-apps)
if ((${#need[@]})); then
	if [[ $(id -u) -ne 0 ]]; then
		echo "[screenshots] please install: ${need[*]}" >&2
		exit 1
	fi
	apt-get update -qq
	DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
		--no-install-recommends "${need[@]}" >/dev/null
fi

# --- processes we start, ended by pid on exit ---------------------------
work=$(mktemp -d /tmp/gvgmap-shots.XXXXXX)
pids=()
cleanup() {
	local p
	for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
		p=${pids[i]}
		kill "$p" 2>/dev/null || true
		for _ in 1 2 3 4 5 6 7 8 9 10; do
			kill -0 "$p" 2>/dev/null || break
			sleep 0.2
		done
		kill -9 "$p" 2>/dev/null || true
	done
	rm -rf "$work"
}
trap cleanup EXIT

if [[ -e /tmp/.X${dnum}-lock ]]; then
	echo "[screenshots] display :$dnum is in use (set SHOT_DISPLAY)" >&2
	exit 1
fi
Xvfb ":$dnum" -screen 0 1600x1000x24 -nolisten tcp >"$work/xvfb.log" 2>&1 &
pids+=($!)
export DISPLAY=":$dnum"
for _ in $(seq 50); do xwininfo -root >/dev/null 2>&1 && break; sleep 0.2; done
xwininfo -root >/dev/null
# A fresh HOME: default RawLogViewer/SceneViewer3D settings, no user config.
export HOME=$work/home NO_AT_BRIDGE=1
mkdir -p "$HOME"
openbox >"$work/openbox.log" 2>&1 &
pids+=($!)
sleep 1

# wait_window NAME [SECONDS]: prints the id of the first window so named
wait_window() {
	local w
	for _ in $(seq $((${2:-60} * 4))); do
		w=$(xdotool search --name "$1" 2>/dev/null | head -1 || true)
		[[ -n $w ]] && { echo "$w"; return 0; }
		sleep 0.25
	done
	echo "[screenshots] window '$1' did not appear" >&2
	return 1
}
# drag BUTTON X0 Y0 X1 Y1: press, move in 10 steps, release
drag() {
	xdotool mousemove "$2" "$3"
	sleep 0.2
	xdotool mousedown "$1"
	sleep 0.2
	for i in 1 2 3 4 5 6 7 8 9 10; do
		xdotool mousemove $(($2 + ($4 - $2) * i / 10)) $(($3 + ($5 - $3) * i / 10))
		sleep 0.05
	done
	xdotool mouseup "$1"
	sleep 0.3
}
# shot FILE: the whole screen, as PNG <= 1600 px wide
shot() {
	import -window root "$work/raw.png"
	convert "$work/raw.png" -strip -resize '1600x1600>' \
		-define png:compression-level=9 "$1"
	echo "[screenshots] wrote $1 ($(stat -c %s "$1") bytes)"
}

# --- which tree rows to select in RawLogViewer ---------------------------
# rawlog-edit lists every observation; in the Actions/SensoryFrame format
# RawLogViewer's tree has 1 row for the root, then per entry 1 row plus 1
# per contained observation/action. rawlog-edit does not list a first
# SensoryFrame that comes before any action (the SENA dataset starts so):
# that frame holds a scan and its features, i.e. 3 rows + 2 for its action.
export LD_LIBRARY_PATH=$(dirname "$plugin")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
(
	cd "$work"
	rawlog-edit -q -p "$plugin" --info -i "$rawlog" >info.txt 2>&1
	rawlog-edit -q -p "$plugin" --list-timestamps -i "$rawlog" \
		--text-file-output list.txt >/dev/null 2>&1
	# export-txt needs non-empty labels: keep only our observations
	rawlog-edit -q -w -p "$plugin" --keep-label GVG_SCAN,GVG_MEETPOINT \
		-i "$rawlog" -o ours.rawlog >/dev/null 2>&1
	rawlog-edit -q -p "$plugin" --export-txt -i ours.rawlog >/dev/null 2>&1
)
[[ -f $work/list.txt && -f $work/ours_GVG_SCAN.txt ]] || {
	echo "[screenshots] rawlog-edit could not read $rawlog" >&2
	exit 1
}
scans=$(sed -n 's/.*"scans": *\([0-9]*\).*/\1/p' "$out/report.json")
listed=$(grep -c 'CObservationGvgScanFeatures$' "$work/list.txt" || true)
if grep -q 'Actions/SensoryFrame format *: Yes' "$work/info.txt"; then
	sf=1
	skipped=$((5 * (scans - listed)))
else
	sf=0
	skipped=0
fi
# Scan to show: the most informative one whose text fits in the pane
# (<= 12 segments): valid corridor, then events, then hypotheses, then the
# fewest segments.
best_ts=$(awk 'NR > 1 {
		score = ($2 <= 12 ? 8 : 0) + 4 * ($3 != 0) + 2 * ($8 > 0) + ($9 > 0)
		if (best == "" || score > bs || (score == bs && $2 < bseg)) {
			best = $1; bs = score; bseg = $2
		}
	} END { print best }' "$work/ours_GVG_SCAN.txt")
read -r feat_node meet_node < <(awk -v sf="$sf" -v skip="$skipped" \
	-v ts="$best_ts" '
	BEGIN { node = 1 + skip; feat = -1; meet = -1 }
	{
		cls = $NF
		if (sf && cls == "mrpt::obs::CObservation2DRangeScan") {
			if (started) node += 2     # the CActionCollection before it
			node++                     # this CSensoryFrame
			started = 1
		}
		node++
		if (cls ~ /CObservationGvgScanFeatures$/ && $1 == ts && feat < 0)
			feat = node - 1
		if (cls ~ /CObservationGvgMeetPoint$/ && meet < 0)
			meet = node - 1
	}
	END { print feat, meet }' "$work/list.txt")
feat_node=${FEATURES_NODE:-$feat_node}
meet_node=${MEETPOINT_NODE:-$meet_node}
echo "[screenshots] tree rows: scan features $feat_node (t=$best_ts), meet-point $meet_node"

# --- RawLogViewer ---------------------------------------------------------
tree_top=116    # screen y of the tree's first row
row_h=17        # CRawlogTreeView::ROW_HEIGHT
scrolled=0
# select_row N: scrolls the tree (1 row per wheel step) and clicks row N
select_row() {
	local n=$1 want view
	want=$((n > 10 ? n - 10 : 0))
	xdotool mousemove 200 400
	if ((want > scrolled)); then
		xdotool click --repeat $((want - scrolled)) --delay 3 5
	elif ((want < scrolled)); then
		xdotool click --repeat $((scrolled - want)) --delay 3 4
	fi
	scrolled=$want
	sleep 0.5
	view=$((n - want))
	xdotool mousemove 300 $((tree_top + view * row_h + row_h / 2)) click 1
	sleep 1.5
	# the selected row is painted (0,200,200)
	import -window root "$work/check.png"
	local y px
	y=$((tree_top + view * row_h + row_h / 2))
	px=$(convert "$work/check.png" -format \
		"%[fx:int(255*p{545,$y}.r)] %[fx:int(255*p{545,$y}.g)]" info:)
	if ((${px% *} > 60 || ${px#* } < 150)); then
		echo "[screenshots] row $n does not look selected" >&2
		return 1
	fi
}

RawLogViewer -l "$plugin" "$rawlog" >"$work/rawlogviewer.log" 2>&1 &
pids+=($!)
main=$(wait_window "RawlogViewer - Part of the MRPT project" 60)
tip=$(wait_window "Tip of the Day" 30 || true)
sleep 1
if [[ -n $tip ]]; then
	xdotool windowactivate --sync "$tip" || true
	xdotool key Escape
	sleep 1
fi
xdotool windowsize "$main" 1600 981 || true
xdotool windowmove "$main" 0 0 || true
sleep 1
# widen the tree so that "ClassName : sensorLabel" fits
drag 1 402 600 560 600
if [[ $feat_node -gt 0 ]]; then
	select_row "$feat_node"
	xdotool mousemove 1590 990
	sleep 0.5
	shot "$shots/rawlogviewer.png"
fi
if [[ $meet_node -gt 0 ]]; then
	select_row "$meet_node"
	xdotool mousemove 1590 990
	sleep 0.5
	shot "$shots/rawlogviewer-meetpoint.png"
fi
kill "${pids[-1]}"
wait "${pids[-1]}" 2>/dev/null || true
unset 'pids[-1]'

# --- SceneViewer3D --------------------------------------------------------
SceneViewer3D "$scene" >"$work/sceneviewer3d.log" 2>&1 &
pids+=($!)
main=$(wait_window "SceneViewer3D - Part of the MRPT project" 90)
xdotool windowsize "$main" 1600 981 || true
xdotool windowmove "$main" 0 0 || true
xdotool mousemove 1590 990
sleep 4
shot "$shots/sceneviewer3d-overview.png"
# zoom in (3 % a wheel step), pan (right drag), zoom out a bit
xdotool mousemove 840 510
xdotool click --repeat 45 --delay 50 4
sleep 0.5
drag 3 500 634 671 570
xdotool mousemove 840 510
xdotool click --repeat 4 --delay 100 5
xdotool mousemove 1590 990
sleep 3
shot "$shots/sceneviewer3d.png"
echo "[screenshots] done"
