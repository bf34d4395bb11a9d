#!/usr/bin/env bash
# Installs FlightGear (Debian 12's flightgear 2020.3, about 1.8 GB) and what runs it headless,
# and puts motioncue's protocol (configs/flightgear/motioncue.xml) where fgfs finds it:
# $FG_ROOT/Protocol/. Run as root. Idempotent. Usage: deploy/install-flightgear.sh [FG_ROOT]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

packages=(flightgear xvfb xauth dbus)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

fg_root=${1:-/usr/share/games/flightgear}
[ -d "$fg_root/Protocol" ] || { echo "no $fg_root/Protocol: is FG_ROOT right?" >&2; exit 1; }
install -m 0644 "$here/configs/flightgear/motioncue.xml" "$fg_root/Protocol/motioncue.xml"
echo "FlightGear present; motioncue's protocol in $fg_root/Protocol/motioncue.xml"
