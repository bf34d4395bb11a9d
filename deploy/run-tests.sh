#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (as root) and runs every motioncue test: unit, behaviour and
# multi-process integration on loopback, a real FlightGear flight among them. Each test runs
# twice (ctest --repeat until-fail:2), two at a time, as the project requires.
# Usage: deploy/run-tests.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$here/build"}

bash "$here/deploy/install-deps.sh"
bash "$here/deploy/install-flightgear.sh"  # a real fgfs flight is one of the tests (1.8 GB)
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOTIONCUE_WERROR=ON
cmake --build "$build" -j2
ctest --test-dir "$build" -j2 --output-on-failure --repeat until-fail:2 --timeout 600
