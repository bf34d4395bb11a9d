#!/usr/bin/env bash
# Creates what DDS Security needs for a motioncue deployment, under DIR:
#   DIR/ca.pem, DIR/ca.key           one CA (ECDSA P-256) for identities and permissions
#   DIR/governance.xml, .p7s         the domain's rules, signed by the CA
#   DIR/ROLE/cert.pem, key.pem       each role's identity (subject O=motioncue, CN=ROLE)
#   DIR/ROLE/permissions.xml, .p7s   what the role may publish and subscribe, signed
# for the roles flight, washout, actuators, platform, supervisor, instructor, recorder and
# bench (motioncue-bench: it plays the flight and reads the platform's state; keep its key off
# a simulator's network).
#
# Governance: no participant joins without authenticating (PKI-DH) and being allowed by its
# permissions; every RTPS message is signed (AES-GMAC: nothing unsigned is accepted);
# discovery and liveliness are protected; on the command and status topics (motion, parameter
# and flight commands, parameter targets and status, the supervisor's status, which names the
# pilot) the payload is encrypted; on the loop-rate streams, which carry no personal data and
# sit on the latency path, it is only signed (with the message), unless --streams encrypt.
#
# Copy to each computer DIR/ca.pem, DIR/governance.p7s and the directory of each role it runs;
# DIR/ca.key stays on the computer that made the PKI (or offline).
#
# Usage: deploy/security/make-pki.sh DIR [--streams sign|encrypt] [--domains MIN-MAX] [--days N]
set -euo pipefail

usage() {
  sed -n 's/^# Usage: //p' "$0" >&2
  exit 2
}
[ $# -ge 1 ] || usage
dir=$1
shift
streams=sign
domains=0-101
days=3650
while [ $# -gt 0 ]; do
  case $1 in
    --streams) streams=${2:-}; shift 2 ;;
    --domains) domains=${2:-}; shift 2 ;;
    --days) days=${2:-}; shift 2 ;;
    *) usage ;;
  esac
done
# "sign": the stream payloads in clear inside RTPS messages that are signed whole (the
# governance's rtps_protection_kind). A payload signed on its own (data_protection_kind SIGN)
# is not decoded by Fast DDS 2.9.1's readers ("Error decoding encoded payload" for every
# sample), so it is not used.
case $streams in
  sign) stream_kind=NONE ;;
  encrypt) stream_kind=ENCRYPT ;;
  *) echo "make-pki.sh: --streams: '$streams' is not sign or encrypt" >&2; exit 2 ;;
esac
if ! [[ $domains =~ ^([0-9]+)-([0-9]+)$ ]] || [ "${BASH_REMATCH[1]}" -gt "${BASH_REMATCH[2]}" ]; then
  echo "make-pki.sh: --domains: '$domains' is not MIN-MAX" >&2
  exit 2
fi
dmin=${BASH_REMATCH[1]}
dmax=${BASH_REMATCH[2]}
command -v openssl >/dev/null || { echo "make-pki.sh: openssl is not installed" >&2; exit 1; }

mkdir -p "$dir"
umask 077
t=motioncue
# Topics, as the services name them (common/dds/include/motioncue/dds/participant.hpp).
aircraft=$t/aircraft_motion phase=$t/flight_phase flightcmd=$t/flight_command
pose=$t/platform_pose actuator=$t/actuator_command state=$t/platform_state
targets=$t/param_targets pstatus=$t/param_status motion=$t/motion_command
request=$t/param_request supstatus=$t/supervisor_status

# What each role publishes and subscribes (space-separated topics; "$t/*" is every topic).
declare -A pub sub
pub[flight]="$aircraft $phase"
sub[flight]="$flightcmd"
pub[washout]="$pose $pstatus"
sub[washout]="$aircraft $targets"
pub[actuators]="$actuator"
sub[actuators]="$pose"
pub[platform]="$state"
sub[platform]="$actuator $motion"
pub[supervisor]="$targets $supstatus"
sub[supervisor]="$request $phase"
pub[instructor]="$motion $request $flightcmd"
sub[instructor]="$t/*"
pub[recorder]=""
sub[recorder]="$t/*"
pub[bench]="$aircraft"
sub[bench]="$state"
roles=(flight washout actuators platform supervisor instructor recorder bench)

if [ ! -f "$dir/ca.key" ]; then
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/ca.key"
  openssl req -new -x509 -sha256 -key "$dir/ca.key" -out "$dir/ca.pem" -days "$days" \
    -subj "/O=motioncue/CN=motioncue CA" 2>/dev/null
fi

topic_rule() {  # expression, data protection kind
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>$2</data_protection_kind>
        </topic_rule>
EOF
}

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
  for topic in "$aircraft" "$pose" "$actuator" "$state"; do topic_rule "$topic" "$stream_kind"; done
  topic_rule "$t/*" ENCRYPT
  cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} >"$dir/governance.xml"
openssl smime -sign -in "$dir/governance.xml" -text -out "$dir/governance.p7s" \
  -signer "$dir/ca.pem" -inkey "$dir/ca.key"

topics_xml() {
  for topic in $1; do echo "            <topic>$topic</topic>"; done
}

# A day back: a computer whose clock runs behind the one that made the PKI still accepts it.
not_before=$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
for role in "${roles[@]}"; do
  d=$dir/$role
  mkdir -p "$d"
  if [ ! -f "$d/key.pem" ]; then
    openssl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem"
    openssl req -new -sha256 -key "$d/key.pem" -out "$d/cert.csr" -subj "/O=motioncue/CN=$role"
    openssl x509 -req -sha256 -in "$d/cert.csr" -CA "$dir/ca.pem" -CAkey "$dir/ca.key" \
      -CAcreateserial -out "$d/cert.pem" -days "$days" 2>/dev/null
    rm -f "$d/cert.csr"
  fi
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
        <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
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
  openssl smime -sign -in "$d/permissions.xml" -text -out "$d/permissions.p7s" \
    -signer "$dir/ca.pem" -inkey "$dir/ca.key"
done
# Private keys stay 0600 (give each to its service's user); the rest may be read by anyone.
chmod 0755 "$dir" "$dir"/*/
chmod 0644 "$dir/ca.pem" "$dir"/governance.* "$dir"/*/cert.pem "$dir"/*/permissions.*
echo "make-pki.sh: CA, governance and identities for ${roles[*]} in $dir (streams: $streams)"
