#!/usr/bin/env bash
# The PKI of a motioncue deployment (DDS Security), kept in one offline directory that no service
# reads; each computer gets a bundle of what it needs.
#
#   make-pki.sh [init] DIR [--streams sign|encrypt] [--origin-auth none|commands|all]
#                          [--domains MIN-MAX] [--days N] [--role-days N] [--force]
#       The CA (ECDSA P-256, v3, with a database: DIR/ca/), the signed governance and, for each
#       role, a v3 identity certificate (O=motioncue, CN=ROLE; CA:FALSE), its key and its signed
#       permissions; DIR/crl.pem, the revocation list. The flags are recorded in DIR/pki.conf. A
#       run again adds what is missing and changes nothing else; one that would change the flags
#       (downgrade the streams' protection, other domains or validity) refuses without --force.
#   make-pki.sh bundle DIR OUT ROLE...
#       What one computer needs for the roles it runs: OUT/ca.pem, governance.p7s, crl.pem and
#       OUT/ROLE/{cert.pem,key.pem,permissions.p7s}. Never the CA's key.
#   make-pki.sh revoke DIR ROLE     revoke the role's certificate; DIR/crl.pem anew
#   make-pki.sh rotate DIR ROLE     revoke it, and a new key and certificate for the role
#   make-pki.sh renew DIR [ROLE...] new certificates (same keys) and permissions for the roles
#                                   (all by default), and the revocation list anew
# After revoke, rotate or renew, copy the new bundles (and crl.pem) to the computers.
#
# Roles: flight, flightgear (the FlightGear bridge, in the flight model's place: the same topics),
# washout, actuators, platform, supervisor, instructor, recorder. The bench's
# role (motioncue-bench: it plays the flight and reads the platform's state) is made only with
# --bench, and granted the test domains 90-101 only: make it in a PKI of its own (its own CA),
# and keep its key off a simulator's network.
#
# Governance: no participant joins without authenticating (PKI-DH) and being allowed by its
# permissions; every RTPS message is signed (AES-GMAC: nothing unsigned is accepted);
# discovery and liveliness are protected; on the command and status topics (motion, parameter
# and flight commands, parameter targets and status, the supervisor's status, which names the
# pilot) the payload is encrypted; on the loop-rate streams, which carry no personal data and
# sit on the latency path, it is only signed (with the message), unless --streams encrypt.
# Origin authentication (--origin-auth, by default on the command and status topics; "all" adds
# the streams): a matched reader, the recorder say, holds no key with which to forge another
# writer's submessages to the other readers.
#
# Usage: deploy/security/make-pki.sh [init] DIR [--streams sign|encrypt] [--origin-auth none|commands|all] [--domains MIN-MAX] [--days N] [--role-days N] [--bench] [--force] | bundle DIR OUT ROLE... | revoke DIR ROLE | rotate DIR ROLE | renew DIR [ROLE...]
set -euo pipefail

usage() {
  sed -n 's/^# Usage: //p' "$0" >&2
  exit 2
}
die() {
  echo "make-pki.sh: $*" >&2
  exit 1
}
command -v openssl >/dev/null || die "openssl is not installed"

t=motioncue
# Topics, as the services name them (common/dds/include/motioncue/dds/participant.hpp).
aircraft=$t/aircraft_motion phase=$t/flight_phase flightcmd=$t/flight_command
pose=$t/platform_pose actuator=$t/actuator_command state=$t/platform_state
pstate=$t/platform_status  # the state at 25 Hz and on every change: what instructors follow
targets=$t/param_targets pstatus=$t/param_status motion=$t/motion_command
request=$t/param_request supstatus=$t/supervisor_status
cuemon=$t/cue_monitor basemon=$t/base_monitor  # the display streams (idl/Monitor.idl)

# What each role publishes and subscribes (space-separated topics; "$t/*" is every topic).
declare -A pub sub
pub[flight]="$aircraft $phase"
sub[flight]="$flightcmd"
pub[flightgear]="$aircraft $phase"
sub[flightgear]="$flightcmd"
pub[washout]="$pose $pstatus $cuemon"
sub[washout]="$aircraft $targets"
pub[actuators]="$actuator"
sub[actuators]="$pose"
pub[platform]="$state $pstate $basemon"
sub[platform]="$actuator $motion"
pub[supervisor]="$targets $supstatus"
sub[supervisor]="$request $phase"
pub[instructor]="$motion $request $flightcmd"
sub[instructor]="$t/*"
# The browser station commands as an instructor does, with an identity of its own (its computer's
# service user holds its key; it is revoked on its own).
pub[station]="$motion $request $flightcmd"
sub[station]="$t/*"
pub[recorder]=""
sub[recorder]="$t/*"
pub[bench]="$aircraft"
sub[bench]="$state"
all_roles=(flight flightgear washout actuators platform supervisor instructor station recorder bench)

known_role() {
  local r
  for r in "${all_roles[@]}"; do [ "$r" = "$1" ] && return 0; done
  return 1
}

# --- the CA and its database -------------------------------------------------------------------

ca_conf() {  # DIR: the openssl ca configuration of the CA in DIR
  cat <<EOF
[ ca ]
default_ca = motioncue
[ motioncue ]
dir = $1/ca
database = \$dir/index.txt
new_certs_dir = \$dir/issued
serial = \$dir/serial
crlnumber = \$dir/crlnumber
default_md = sha256
default_crl_days = 400
policy = names
unique_subject = no
copy_extensions = none
[ names ]
organizationName = supplied
commonName = supplied
[ role_cert ]
basicConstraints = critical,CA:FALSE
keyUsage = critical,digitalSignature
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF
}

make_ca() {  # DIR
  local dir=$1
  mkdir -p "$dir/ca/issued"
  : >"$dir/ca/index.txt"
  echo 1000 >"$dir/ca/serial"
  echo 1000 >"$dir/ca/crlnumber"
  ca_conf "$dir" >"$dir/ca/openssl.cnf"
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/ca.key"
  openssl req -new -x509 -sha256 -key "$dir/ca.key" -out "$dir/ca.pem" -days "$days" \
    -subj "/O=motioncue/CN=motioncue CA" \
    -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -addext "subjectKeyIdentifier=hash" 2>/dev/null
}

gencrl() {  # DIR
  openssl ca -batch -config "$1/ca/openssl.cnf" -cert "$1/ca.pem" -keyfile "$1/ca.key" \
    -gencrl -out "$1/crl.pem" 2>/dev/null
  chmod 0644 "$1/crl.pem"
}

# A day back: a computer whose clock runs behind the one that made the PKI still accepts it.
back=$(date -u -d "-1 day" +%Y%m%d%H%M%SZ)

issue_cert() {  # DIR ROLE: a certificate for the role's key, valid role_days from a day back
  local dir=$1 role=$2 d=$1/$2
  openssl req -new -sha256 -key "$d/key.pem" -out "$d/cert.csr" -subj "/O=motioncue/CN=$role"
  openssl ca -batch -config "$dir/ca/openssl.cnf" -cert "$dir/ca.pem" -keyfile "$dir/ca.key" \
    -extensions role_cert -startdate "$back" \
    -enddate "$(date -u -d "+$role_days days" +%Y%m%d%H%M%SZ)" -notext \
    -in "$d/cert.csr" -out "$d/cert.pem" 2>/dev/null
  rm -f "$d/cert.csr"
  chmod 0644 "$d/cert.pem"
}

new_key() {  # DIR ROLE
  mkdir -p "$1/$2"
  chmod 0755 "$1/$2"
  (umask 077 && openssl ecparam -name prime256v1 -genkey -noout -out "$1/$2/key.pem")
}

# --- governance and permissions ----------------------------------------------------------------

topic_rule() {  # expression, data protection kind, metadata (submessage) protection kind
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$3</metadata_protection_kind>
          <data_protection_kind>$2</data_protection_kind>
        </topic_rule>
EOF
}

sign() {  # DIR FILE.xml: FILE.p7s, signed by the CA
  openssl smime -sign -in "$2" -text -out "${2%.xml}.p7s" -signer "$1/ca.pem" -inkey "$1/ca.key"
  chmod 0644 "$2" "${2%.xml}.p7s"
}

write_governance() {  # DIR
  # "sign": the stream payloads in clear inside RTPS messages that are signed whole (the
  # governance's rtps_protection_kind). A payload signed on its own (data_protection_kind SIGN)
  # is not decoded by Fast DDS 2.9.1's readers ("Error decoding encoded payload" for every
  # sample), so it is not used.
  local stream_kind=NONE stream_meta=SIGN command_meta=SIGN
  [ "$streams" = encrypt ] && stream_kind=ENCRYPT
  # Origin authentication: each submessage carries, beside the MAC every matched reader can
  # check (and so could forge), one MAC per receiving participant made with a key only that
  # participant and the writer hold (DDS-Security 1.1, 9.5.3.3): a reader cannot forge the
  # writer's messages to the others.
  [ "$origin" != none ] && command_meta=SIGN_WITH_ORIGIN_AUTHENTICATION
  [ "$origin" = all ] && stream_meta=SIGN_WITH_ORIGIN_AUTHENTICATION
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>SIGN</discovery_protection_kind>
      <liveliness_protection_kind>SIGN</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
EOF
    for topic in "$aircraft" "$pose" "$actuator" "$state"; do topic_rule "$topic" "$stream_kind" "$stream_meta"; done
    topic_rule "$t/*" ENCRYPT "$command_meta"
    cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  } >"$1/governance.xml"
  sign "$1" "$1/governance.xml"
}

topics_xml() {
  for topic in $1; do echo "            <topic>$topic</topic>"; done
}

# The bench's grant: the test domains (90-101) only, within the PKI's, so that its key, a
# measuring tool's, moves nothing on a simulator's domain.
bench_domains() {
  local lo=$((dmin > 90 ? dmin : 90)) hi=$((dmax < 101 ? dmax : 101))
  [ "$lo" -le "$hi" ] || die "--bench: the domains $domains hold no test domain (90-101) for the bench"
  echo "$lo $hi"
}

write_permissions() {  # DIR ROLE: valid as long as the role's certificate
  local d=$1/$2 role=$2 gmin=$dmin gmax=$dmax
  if [ "$role" = bench ]; then read -r gmin gmax < <(bench_domains); fi
  local not_before not_after
  not_before=$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)
  not_after=$(date -u -d "+$role_days days" +%Y-%m-%dT%H:%M:%S)
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$role">
      <subject_name>CN=$role,O=motioncue</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$gmin</min><max>$gmax</max></id_range></domains>
EOF
    if [ -n "${pub[$role]}" ]; then
      printf '        <publish>\n          <topics>\n%s\n          </topics>\n        </publish>\n' \
        "$(topics_xml "${pub[$role]}")"
    fi
    if [ -n "${sub[$role]}" ]; then
      printf '        <subscribe>\n          <topics>\n%s\n          </topics>\n        </subscribe>\n' \
        "$(topics_xml "${sub[$role]}")"
    fi
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$d/permissions.xml"
  sign "$1" "$d/permissions.xml"
}

# --- the recorded flags ------------------------------------------------------------------------

conf_line() { echo "streams=$streams origin=$origin domains=$domains days=$days role_days=$role_days bench=$bench"; }

origin_rank() { case $1 in none) echo 0 ;; commands) echo 1 ;; *) echo 2 ;; esac; }

load_conf() {  # DIR: the flags it was made with
  [ -f "$1/pki.conf" ] || die "$1 has no pki.conf: not a PKI made by make-pki.sh"
  local k v
  origin=none  # made before --origin-auth existed
  for kv in $(cat "$1/pki.conf"); do
    k=${kv%%=*} v=${kv#*=}
    case $k in
      streams) streams=$v ;;
      origin) origin=$v ;;
      domains) domains=$v ;;
      days) days=$v ;;
      role_days) role_days=$v ;;
      bench) bench=$v ;;
    esac
  done
  parse_domains
}

parse_domains() {
  if ! [[ $domains =~ ^([0-9]+)-([0-9]+)$ ]] || [ "${BASH_REMATCH[1]}" -gt "${BASH_REMATCH[2]}" ]; then
    echo "make-pki.sh: --domains: '$domains' is not MIN-MAX" >&2
    exit 2
  fi
  dmin=${BASH_REMATCH[1]}
  dmax=${BASH_REMATCH[2]}
}

require_ca() {  # DIR: the CA's own directory (its key and database), not a bundle
  [ -f "$1/ca.key" ] && [ -f "$1/ca/index.txt" ] ||
    die "$1 holds no CA key and database: run this where the PKI was made (the offline directory)"
  load_conf "$1"
}

roles_made() {
  local r
  for r in "${all_roles[@]}"; do
    [ "$r" = bench ] && [ "$bench" != yes ] && continue
    echo "$r"
  done
}

# --- the commands ------------------------------------------------------------------------------

cmd_init() {
  [ $# -ge 1 ] || usage
  local dir=$1 force=no
  shift
  streams=sign origin=commands domains=0-101 days=3650 role_days=365 bench=no
  local given=()
  while [ $# -gt 0 ]; do
    case $1 in
      --streams) streams=${2:-}; given+=(streams); shift 2 ;;
      --origin-auth) origin=${2:-}; given+=(origin); shift 2 ;;
      --domains) domains=${2:-}; given+=(domains); shift 2 ;;
      --days) days=${2:-}; given+=(days); shift 2 ;;
      --role-days) role_days=${2:-}; given+=(role_days); shift 2 ;;
      --bench) bench=yes; given+=(bench); shift ;;
      --force) force=yes; shift ;;
      *) usage ;;
    esac
  done
  case $streams in
    sign | encrypt) ;;
    *) echo "make-pki.sh: --streams: '$streams' is not sign or encrypt" >&2; exit 2 ;;
  esac
  case $origin in
    none | commands | all) ;;
    *) echo "make-pki.sh: --origin-auth: '$origin' is not none, commands or all" >&2; exit 2 ;;
  esac
  [[ $days =~ ^[0-9]+$ && $days -ge 1 ]] || { echo "make-pki.sh: --days: '$days' is not a number of days" >&2; exit 2; }
  [[ $role_days =~ ^[0-9]+$ && $role_days -ge 1 && $role_days -le $days ]] ||
    { echo "make-pki.sh: --role-days: '$role_days' is not 1 to --days ($days)" >&2; exit 2; }
  parse_domains
  if [ "$bench" = yes ]; then bench_domains >/dev/null; fi
  if [ -f "$dir/ca.pem" ] && [ ! -f "$dir/ca.key" ]; then
    die "$dir has ca.pem but no ca.key (a bundle, or the key moved offline): a new CA here would replace ca.pem and every certificate would fail; run make-pki.sh where ca.key is"
  fi
  mkdir -p "$dir"
  chmod 0700 "$dir"
  local wanted
  wanted=$(conf_line)
  if [ -f "$dir/pki.conf" ]; then
    local had
    had=$(cat "$dir/pki.conf")
    if [ "$had" != "$wanted" ] && [ "$force" != yes ]; then
      # Flags not given keep the recorded ones; any given that differ refuse.
      local saved_given=("${given[@]}") s=$streams o=$origin dm=$domains dy=$days rd=$role_days b=$bench
      load_conf "$dir"
      for g in "${saved_given[@]}"; do
        case $g in
          streams) [ "$s" = "$streams" ] || die "$dir was made with --streams $streams: refusing --streams $s without --force" ;;
          origin) if [ "$(origin_rank "$o")" -lt "$(origin_rank "$origin")" ]; then
                    die "$dir was made with --origin-auth $origin: refusing the weaker --origin-auth $o without --force"
                  fi
                  origin=$o ;;
          domains) [ "$dm" = "$domains" ] || die "$dir was made with --domains $domains: refusing --domains $dm without --force" ;;
          days) [ "$dy" = "$days" ] || die "$dir was made with --days $days: refusing --days $dy without --force" ;;
          role_days) [ "$rd" = "$role_days" ] || die "$dir was made with --role-days $role_days: refusing --role-days $rd without --force" ;;
          bench) bench=$b ;;
        esac
      done
      wanted=$(conf_line)
    fi
  fi
  local resign=no
  [ -f "$dir/pki.conf" ] && [ "$(cat "$dir/pki.conf")" != "$wanted" ] && resign=yes
  [ -f "$dir/ca.key" ] || { make_ca "$dir"; resign=yes; }
  echo "$wanted" >"$dir/pki.conf"
  [ -f "$dir/governance.p7s" ] && [ $resign = no ] || write_governance "$dir"
  for role in $(roles_made); do
    if [ ! -f "$dir/$role/key.pem" ]; then
      new_key "$dir" "$role"
      issue_cert "$dir" "$role"
      write_permissions "$dir" "$role"
    elif [ $resign = yes ] || [ ! -f "$dir/$role/permissions.p7s" ]; then
      write_permissions "$dir" "$role"
    fi
  done
  gencrl "$dir"
  chmod 0644 "$dir/ca.pem"
  echo "make-pki.sh: CA, governance and identities for $(roles_made | tr '\n' ' ')in $dir ($wanted)"
}

cmd_bundle() {
  [ $# -ge 3 ] || usage
  local dir=$1 out=$2
  shift 2
  load_conf "$dir"
  for role in "$@"; do
    known_role "$role" || die "no role '$role' (roles: ${all_roles[*]})"
    [ -f "$dir/$role/key.pem" ] || die "$dir has no identity for $role"
  done
  mkdir -p "$out"
  chmod 0755 "$out"
  rm -f "$out/ca.key"
  install -m 0644 "$dir/ca.pem" "$dir/governance.p7s" "$dir/crl.pem" "$out/"
  [ -f "$dir/permissions_ca.pem" ] && install -m 0644 "$dir/permissions_ca.pem" "$out/"
  for role in "$@"; do
    mkdir -p "$out/$role"
    chmod 0755 "$out/$role"
    install -m 0644 "$dir/$role/cert.pem" "$dir/$role/permissions.p7s" "$out/$role/"
    install -m 0600 "$dir/$role/key.pem" "$out/$role/"
  done
  echo "make-pki.sh: bundle for $* in $out (no CA key)"
}

cmd_revoke() {
  [ $# -eq 2 ] || usage
  local dir=$1 role=$2
  require_ca "$dir"
  [ -f "$dir/$role/cert.pem" ] || die "$dir has no certificate for '$role'"
  openssl ca -batch -config "$dir/ca/openssl.cnf" -cert "$dir/ca.pem" -keyfile "$dir/ca.key" \
    -revoke "$dir/$role/cert.pem" 2>/dev/null || die "cannot revoke $role (already revoked?)"
  gencrl "$dir"
  echo "make-pki.sh: $role revoked; copy $dir/crl.pem (or new bundles) to every computer"
}

cmd_rotate() {
  [ $# -eq 2 ] || usage
  local dir=$1 role=$2
  require_ca "$dir"
  known_role "$role" || die "no role '$role'"
  if [ -f "$dir/$role/cert.pem" ]; then
    openssl ca -batch -config "$dir/ca/openssl.cnf" -cert "$dir/ca.pem" -keyfile "$dir/ca.key" \
      -revoke "$dir/$role/cert.pem" 2>/dev/null || true  # already revoked: fine
  fi
  new_key "$dir" "$role"
  issue_cert "$dir" "$role"
  write_permissions "$dir" "$role"
  gencrl "$dir"
  echo "make-pki.sh: $role has a new key and certificate (the old one revoked)"
}

cmd_renew() {
  [ $# -ge 1 ] || usage
  local dir=$1
  shift
  require_ca "$dir"
  local roles=("$@")
  [ ${#roles[@]} -gt 0 ] || mapfile -t roles < <(roles_made)
  for role in "${roles[@]}"; do
    [ -f "$dir/$role/key.pem" ] || die "$dir has no key for '$role'"
    issue_cert "$dir" "$role"
    write_permissions "$dir" "$role"
  done
  gencrl "$dir"
  echo "make-pki.sh: renewed ${roles[*]} for $role_days days"
}

[ $# -ge 1 ] || usage
case $1 in
  init) shift; cmd_init "$@" ;;
  bundle) shift; cmd_bundle "$@" ;;
  revoke) shift; cmd_revoke "$@" ;;
  rotate) shift; cmd_rotate "$@" ;;
  renew) shift; cmd_renew "$@" ;;
  -*) usage ;;
  *) cmd_init "$@" ;;
esac
