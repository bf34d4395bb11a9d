#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (as root), builds motioncue and runs the main job: the whole
# suite on loopback (separate processes over DDS, the simulated base, the touch-and-go
# scenario), with live progress, a summary, and a recording in out/suite/.
# Usage: deploy/run-demo.sh [extra motioncue-suite options, e.g. --scenario FILE]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build"
bash "$here/deploy/install-deps.sh"
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$build" -j2
cd "$here"
# The default pilot profile: AW4G in flight, the ground-handling set from touchdown (schedule).
# Reliable streams, so that the recording holds every sample (the real-time default is
# best effort: add --streams best-effort to see it).
exec "$build/services/motioncue-suite" --domain 42 --pilot default --streams reliable \
  --out "$here/out/suite" "$@"
