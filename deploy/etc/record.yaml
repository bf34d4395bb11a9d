# motioncue@record: records every topic under /var/lib/motioncue/record (its working directory).
# Every computer of one simulator uses the same domain and transport.
domain: 7
transport: lan
# Without multicast, one of (or both):
# discovery-server: 192.168.10.1:11811
# peers: 192.168.10.1,192.168.10.2,192.168.10.3
# DDS Security (deploy/security/make-pki.sh): this service takes its own role from the directory.
# security: /etc/motioncue/security
out: recording
idle: 0
