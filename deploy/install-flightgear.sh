#!/usr/bin/env bash
# Installs FlightGear (Debian 12's flightgear 2020.3, about 1.8 GB) and what runs it headless,
# and puts motioncue's protocol (configs/flightgear/motioncue.xml) where fgfs finds it:
# $FG_ROOT/Protocol/. Run as root. Idempotent. Usage: deploy/install-flightgear.sh [FG_ROOT]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

bash "$here/deploy/apt-install.sh" flightgear xvfb xauth dbus

fg_root=${1:-/usr/share/games/flightgear}
[ -d "$fg_root/Protocol" ] || { echo "no $fg_root/Protocol: is FG_ROOT right?" >&2; exit 1; }
install -m 0644 "$here/configs/flightgear/motioncue.xml" "$fg_root/Protocol/motioncue.xml"
echo "FlightGear present; motioncue's protocol in $fg_root/Protocol/motioncue.xml"
