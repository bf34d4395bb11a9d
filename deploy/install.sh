#!/usr/bin/env bash
# Builds and installs motioncue on a simulator computer under PREFIX (default /opt/motioncue):
# the executables in PREFIX/bin, the configs in PREFIX/share/configs, example service files in
# PREFIX/share/motioncue/etc (copied to /etc/motioncue where none is there yet), the systemd
# units for this prefix, and the system user motioncue that the units run as.
# Usage (as root): deploy/install.sh [PREFIX]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
prefix=${1:-/opt/motioncue}
bash "$here/deploy/install-deps.sh"
cmake -S "$here" -B "$here/build-release" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DMOTIONCUE_BUILD_TESTS=OFF -DMOTIONCUE_BUILD_BENCHMARKS=OFF
cmake --build "$here/build-release" -j2
cmake --install "$here/build-release" --prefix "$prefix"
mkdir -p "$prefix/share/motioncue" /etc/motioncue
rm -rf "$prefix/share/configs" "$prefix/share/motioncue/etc"
cp -r "$here/configs" "$prefix/share/configs"
cp -r "$here/deploy/etc" "$prefix/share/motioncue/etc"
cp -r "$here/deploy/security" "$prefix/share/motioncue/security"
for f in "$here"/deploy/etc/*; do
  [ -e "/etc/motioncue/$(basename "$f")" ] || install -m 0644 "$f" /etc/motioncue/
done
getent passwd motioncue >/dev/null ||
  useradd --system --user-group --home-dir /var/lib/motioncue --no-create-home \
    --shell /usr/sbin/nologin motioncue
bash "$here/deploy/systemd/render.sh" "$prefix" "$here/build-release/units"
install -m 0644 "$here"/build-release/units/*.service /etc/systemd/system/
systemctl daemon-reload 2>/dev/null || true
cat <<MSG
installed under $prefix. Next:
  edit /etc/motioncue/<service>.yaml (check one with: $prefix/bin/motioncue-<service> --config FILE --check)
  with DDS Security: $prefix/share/motioncue/security/make-pki.sh DIR on one computer, copy ca.pem,
    governance.p7s and the roles this computer runs to /etc/motioncue/security, chown -R motioncue
  systemctl enable --now motioncue@platform motioncue@actuators motioncue@washout   (and so on)
MSG
