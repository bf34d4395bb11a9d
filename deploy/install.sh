#!/usr/bin/env bash
# Builds and installs motioncue on a simulator computer under PREFIX (default /opt/motioncue),
# with the configs under PREFIX/share/configs and the systemd unit template.
# Usage (as root): deploy/install.sh [PREFIX]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
prefix=${1:-/opt/motioncue}
bash "$here/deploy/install-deps.sh"
cmake -S "$here" -B "$here/build-release" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DMOTIONCUE_BUILD_TESTS=OFF -DMOTIONCUE_BUILD_BENCHMARKS=OFF
cmake --build "$here/build-release" -j2
cmake --install "$here/build-release" --prefix "$prefix"
mkdir -p "$prefix/share" /etc/motioncue
rm -rf "$prefix/share/configs"
cp -r "$here/configs" "$prefix/share/configs"
install -m 0644 "$here/deploy/systemd/motioncue@.service" /etc/systemd/system/motioncue@.service
echo "installed under $prefix; put each service's options in /etc/motioncue/<service>.yaml"
