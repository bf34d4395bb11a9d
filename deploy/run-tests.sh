#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (as root) and runs every motioncue test: unit, behaviour and
# multi-process integration on loopback, a real FlightGear flight and a real browser among them.
# Each test runs twice (ctest --repeat until-fail:2), two at a time, as the project requires.
# Usage: deploy/run-tests.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$here/build"}

bash "$here/deploy/install-deps.sh"
bash "$here/deploy/install-flightgear.sh"  # a real fgfs flight is one of the tests (1.8 GB)
# The browser station's test drives a real browser (about 300 MB installed, 30 s).
bash "$here/deploy/apt-install.sh" chromium chromium-driver python3-selenium
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOTIONCUE_WERROR=ON
cmake --build "$build" -j2
status=0
ctest --test-dir "$build" -j2 --output-on-failure --repeat until-fail:2 --timeout 600 || status=$?
if [ "$status" -ne 0 ]; then
  # Again at the very end, where a CI excerpt shows it: each failed test's failed assertions.
  echo "=== what failed, from $build/Testing/Temporary/LastTest.log ==="
  awk '/ Testing: /{buf=""; name=$3}
       {buf=buf $0 "\n"}
       /" end time: /{if (buf ~ /Test Failed/) {
         n=split(buf, l, "\n"); print "--- " name
         for (i=1; i<=n; i++) if (l[i] ~ /: Failure$/) for (j=i; j<i+7 && j<=n; j++) print l[j]
       }}' "$build/Testing/Temporary/LastTest.log" | cut -c1-300 | tail -n 60
fi
exit "$status"
