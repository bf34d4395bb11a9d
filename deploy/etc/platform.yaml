# motioncue@platform: the motion-base I/O (on the motion computer).
# Every computer of one simulator uses the same domain and transport.
domain: 7
transport: lan
# Without multicast, one of (or both):
# discovery-server: 192.168.10.1:11811
# peers: 192.168.10.1,192.168.10.2,192.168.10.3
# DDS Security (deploy/security/make-pki.sh): this service takes its own role from the directory.
# security: /etc/motioncue/security
realtime: true
# The hardwired stop button, e.g. a GPIO line: pressed (1) or unreadable, the base stops.
# stop-input: /sys/class/gpio/gpio17/value
