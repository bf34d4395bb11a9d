#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (as root), builds motioncue and runs the main job.
# Usage: deploy/run-demo.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$here/build"}

bash "$here/deploy/install-deps.sh"
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$build" -j2
out="$here/out"
mkdir -p "$out"
for scenario in long-double-pulse vert-double-pulse uncoordinated-roll yaw-ramp; do
  "$build/services/offline/motioncue-offline" --scenario "$scenario" \
    --params "$here/configs/washout/AW4G.yaml" --output "$out/$scenario-AW4G.csv"
done
