# motioncue@actuators: actuator transformation and soft limiting (on the motion computer).
# Every computer of one simulator uses the same domain and transport.
domain: 7
transport: lan
# Without multicast, the computers by unicast: the site's one list (an address a line), or here.
# (A discovery server cannot be combined with security: Fast DDS 2.9.1 has no secure one.)
# peers-file: /etc/motioncue/peers
# peers: 192.168.10.1,192.168.10.2,192.168.10.3
# DDS Security: this computer's bundle, as deploy/install-security.sh installs it; the service
# takes its own role from it. The unit refuses to start without it (MOTIONCUE_REQUIRE_SECURITY).
security: /etc/motioncue/security
realtime: true
