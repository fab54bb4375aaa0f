#!/usr/bin/env bash
# Installs gvgmap's build and test dependencies from Debian 12 (bookworm)
# packages, only those that are missing. Run as root (or with sudo).
set -euo pipefail
pkgs=(build-essential cmake pkg-config libmrpt-dev mrpt-apps mrpt-common
      libopencv-dev libeigen3-dev libnanoflann-dev libboost-dev nlohmann-json3-dev googletest
      libgtest-dev libbenchmark-dev xvfb imagemagick xauth)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "[gvgmap] all dependencies are installed" >&2
  exit 0
fi
echo "[gvgmap] installing: ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
