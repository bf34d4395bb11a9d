#!/usr/bin/env bash
# One command to fly: FlightGear drives the whole motioncue suite on this computer.
#
#   deploy/run-flightgear.sh [--aircraft NAME] [--airport ICAO] [--in-air] [--headless]
#                            [--seconds N] [--build DIR] [-- FGFS-OPTIONS...]
#
# Installs what it needs (deploy/install-flightgear.sh), starts fgfs sending motioncue's protocol
# to the bridge, starts the suite with the bridge in the flight model's place
# (motioncue-suite --flight flightgear), records into out/flightgear/, parks the base at the end
# and prints the suite's summary. --headless runs fgfs under Xvfb with its drawing off (about
# 190 frames a second here; drawn, software rendering gives 6 to 13). --in-air starts at 3000 ft
# and 100 kt with a little aileron and throttle, so that it moves with nobody at the controls.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
aircraft=c172p airport=KSFO in_air=0 headless=0 seconds=60 build="$here/build"
fg_extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --aircraft) aircraft=$2; shift 2 ;;
    --airport) airport=$2; shift 2 ;;
    --in-air) in_air=1; shift ;;
    --headless) headless=1; shift ;;
    --seconds) seconds=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --) shift; fg_extra=("$@"); break ;;
    *) echo "unknown option $1 (see the header of $0)" >&2; exit 2 ;;
  esac
done

bash "$here/deploy/install-flightgear.sh"
suite="$build/services/motioncue-suite"
[ -x "$suite" ] || suite=$(command -v motioncue-suite) ||
  { echo "no motioncue-suite: build first (deploy/run-tests.sh) or install" >&2; exit 1; }
out="$here/out/flightgear"
mkdir -p "$out"

port=5510 props=5401
fg=(/usr/games/fgfs "--aircraft=$aircraft" "--airport=$airport" --disable-sound
    --disable-terrasync --disable-ai-models "--generic=socket,out,120,127.0.0.1,$port,udp,motioncue"
    "--props=$props")
if [ "$in_air" = 1 ]; then
  fg+=(--in-air --altitude=3000 --vc=100 --prop:/controls/flight/aileron=0.05
       --prop:/controls/engines/engine/throttle=0.8)
fi
if [ "$headless" = 1 ]; then
  fg+=(--geometry=320x240)
  for m in terrain models aircraft clouds; do fg+=("--prop:/sim/rendering/draw-mask/$m=false"); done
  fg=(dbus-run-session -- xvfb-run -a -s "-screen 0 800x600x24" "${fg[@]}")
fi
fg+=("${fg_extra[@]}")

echo "starting FlightGear (log: $out/fgfs.log)"
setsid "${fg[@]}" > "$out/fgfs.log" 2>&1 &
fg_pid=$!
trap 'kill -- -$fg_pid 2>/dev/null || kill $fg_pid 2>/dev/null || true' EXIT
# FlightGear loads for 30 s or so; the bridge holds the base at rest until its sim time runs, so
# the suite may start at once. The flight's --seconds count from FlightGear's first moving frame.
"$suite" --flight flightgear --fg-listen "127.0.0.1:$port" --fg-props "127.0.0.1:$props" \
  --seconds "$seconds" --out "$out"
