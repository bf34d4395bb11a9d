#!/usr/bin/env bash
# Builds and installs motioncue on a simulator computer under PREFIX (default /opt/motioncue):
# the executables in PREFIX/bin, the configs in PREFIX/share/configs, example service files in
# PREFIX/share/motioncue/etc (copied to /etc/motioncue where none is there yet), the systemd
# units for this prefix, and a system user for each service (motioncue-SERVICE, group motioncue)
# that its unit runs as.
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
rm -rf "$prefix/share/motioncue/security"
cp -r "$here/deploy/security" "$prefix/share/motioncue/security"
install -m 0755 "$here/deploy/install-security.sh" "$prefix/share/motioncue/"
for f in "$here"/deploy/etc/*; do
  [ -e "/etc/motioncue/$(basename "$f")" ] || install -m 0644 "$f" /etc/motioncue/
done
# One system user per service (its DDS Security key is its own alone: install-security.sh), all
# in the group motioncue.
getent group motioncue >/dev/null || groupadd --system motioncue
for svc in flight flightgear washout actuators platform supervisor record station; do
  getent passwd "motioncue-$svc" >/dev/null ||
    useradd --system --gid motioncue --home-dir "/var/lib/motioncue/$svc" --no-create-home \
      --shell /usr/sbin/nologin "motioncue-$svc"
done
bash "$here/deploy/systemd/render.sh" "$prefix" "$here/build-release/units"
install -m 0644 "$here"/build-release/units/*.service /etc/systemd/system/
systemctl daemon-reload 2>/dev/null || true
cat <<MSG
installed under $prefix. Next:
  edit /etc/motioncue/<service>.yaml (check one with: $prefix/bin/motioncue-<service> --config FILE --check)
  with DDS Security: on an offline computer, $prefix/share/motioncue/security/make-pki.sh DIR, then
    make-pki.sh bundle DIR BUNDLE ROLE... for this computer's roles; here,
    $prefix/share/motioncue/install-security.sh BUNDLE [--operator USER]  (keys to their own users)
  systemctl enable --now motioncue@platform motioncue@actuators motioncue@washout   (and so on)
MSG
