#!/usr/bin/env bash
# Frame statistics of ORIGINAL vs EDITED under a virtual display (Xvfb + Mesa llvmpipe).
#   bench/render.sh build/demo/dataset build/demo/edited
set -euo pipefail
command -v Xvfb >/dev/null || apt-get install -y -qq xvfb libgl1-mesa-dri
Xvfb :97 -screen 0 1024x768x24 >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb' EXIT
sleep 1
DISPLAY=:97 "$(dirname "$0")/../build/bench/render_bench" "$@"
