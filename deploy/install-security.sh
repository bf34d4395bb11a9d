#!/usr/bin/env bash
# Installs one computer's DDS Security bundle (make-pki.sh bundle, made where the CA is) so that
# one compromised service or account cannot act as another:
#   DEST (default /etc/motioncue/security): root-owned, read-only; ca.pem, governance.p7s,
#     crl.pem and each role's cert.pem and permissions.p7s readable by all;
#   each role's key.pem 0400, owned by that role's own user alone: motioncue-flight,
#     motioncue-washout, motioncue-actuators, motioncue-platform, motioncue-supervisor,
#     motioncue-record (the recorder's), and the instructor's by the operator account that runs
#     the console (--operator USER: never root).
# A bundle holding the CA's key is refused: that key stays offline.
# Usage (as root): deploy/install-security.sh BUNDLE [--dest DIR] [--operator USER]
set -euo pipefail
usage() {
  sed -n 's/^# Usage.*: //p' "$0" >&2
  exit 2
}
die() {
  echo "install-security.sh: $*" >&2
  exit 1
}
[ $# -ge 1 ] || usage
bundle=$1
shift
dest=/etc/motioncue/security
operator=
while [ $# -gt 0 ]; do
  case $1 in
    --dest) dest=${2:-}; shift 2 ;;
    --operator) operator=${2:-}; shift 2 ;;
    *) usage ;;
  esac
done
[ -f "$bundle/ca.pem" ] || die "$bundle is not a bundle (no ca.pem): make one with make-pki.sh bundle"
[ ! -e "$bundle/ca.key" ] && [ ! -d "$bundle/ca" ] ||
  die "$bundle holds the CA's key or database: install a bundle (make-pki.sh bundle), never the CA's directory"

user_of() {  # ROLE: the system user whose key it is
  case $1 in
    recorder) echo motioncue-record ;;
    instructor)
      [ -n "$operator" ] || die "the bundle has the instructor's identity: name its operator account with --operator USER"
      [ "$operator" != root ] || die "--operator root: the instructor's key is an operator's, never root's"
      echo "$operator"
      ;;
    bench) die "the bench's identity is for test domains: not installed on a simulator computer" ;;
    *) echo "motioncue-$1" ;;
  esac
}

install -d -o root -g root -m 0755 "$dest"
for f in ca.pem governance.p7s crl.pem permissions_ca.pem; do
  if [ -f "$bundle/$f" ]; then install -o root -g root -m 0644 "$bundle/$f" "$dest/$f"; fi
done
for d in "$bundle"/*/; do
  role=$(basename "$d")
  owner=$(user_of "$role")
  getent passwd "$owner" >/dev/null || die "no user $owner for the role $role (deploy/install.sh makes the service users)"
  install -d -o root -g root -m 0755 "$dest/$role"
  install -o root -g root -m 0644 "$d/cert.pem" "$d/permissions.p7s" "$dest/$role/"
  install -o "$owner" -g root -m 0400 "$d/key.pem" "$dest/$role/key.pem"
done
echo "install-security.sh: $(ls -d "$bundle"/*/ | xargs -n1 basename | tr '\n' ' ')in $dest, each key its own user's"
