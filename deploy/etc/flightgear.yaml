# motioncue@flightgear: the FlightGear bridge, in the flight model's place (on the host computer:
# run motioncue@flightgear or motioncue@flight, not both). FlightGear, here or on another
# computer, sends motioncue's protocol to `listen` (fgfs --generic=socket,out,120,HOST,5510,udp,
# motioncue); its property server (fgfs --props=5401) lets the instructor pause it.
# Every computer of one simulator uses the same domain and transport.
domain: 7
transport: lan
# Without multicast, the computers by unicast: the site's one list (an address a line), or here.
# peers-file: /etc/motioncue/peers
# DDS Security: this computer's bundle, as deploy/install-security.sh installs it; the bridge
# takes its own role (flightgear) from it. The unit refuses to start without it.
security: /etc/motioncue/security
realtime: true
listen: 0.0.0.0:5510
fg-props: 127.0.0.1:5401
