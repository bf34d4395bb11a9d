#!/usr/bin/env bash
# Makes the systemd units for an install prefix: deploy/systemd/render.sh PREFIX OUTDIR
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: render.sh PREFIX OUTDIR" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$2"
for unit in "$here"/*.service.in; do
  sed "s|@PREFIX@|$1|g" "$unit" >"$2/$(basename "${unit%.in}")"
done
