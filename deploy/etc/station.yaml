# motioncue@station: the instructor station in a browser (on the instructor's computer, or any
# computer the instructor's browser reaches). Every computer of one simulator uses the same domain
# and transport.
domain: 7
transport: lan
# peers-file: /etc/motioncue/peers
# DDS Security: this computer's bundle with the station's role (make-pki.sh bundle DIR BUNDLE
# station), installed by deploy/install-security.sh: the key is motioncue-station's alone.
security: /etc/motioncue/security
# Where browsers reach it. An address other than loopback needs TLS: a certificate the browsers
# trust and its key, readable by motioncue-station (e.g. /etc/motioncue/station-tls/, 0400).
listen: 127.0.0.1:8080
# listen: 192.168.10.5:8443
# tls-cert: /etc/motioncue/station-tls/cert.pem
# tls-key: /etc/motioncue/station-tls/key.pem
# The token browsers need (32+ lower-case hex digits, e.g. openssl rand -hex 16), so that the URL
# stays the same across restarts; without it a new one is drawn at each start (see the journal:
# journalctl -u motioncue@station).
# token-file: /etc/motioncue/station-token
# Sets stored from the page (the unit's state directory).
store-dir: /var/lib/motioncue/station/sets
