#!/usr/bin/env python3
"""Replays a recording of FlightGear's datagrams (motioncue's protocol) to the bridge, with their
recorded timing: what the bridge's integration test and a user without FlightGear fly.

A recording (.fgrec) is a sequence of records: the arrival time (u64, ns, big-endian), the
datagram's length (u16, big-endian) and the datagram. --capture writes one from a live fgfs.

  fg_replay.py RECORDING HOST:PORT [--stall-at S --stall-for S] [--from S] [--seconds S]
  fg_replay.py --capture RECORDING LISTEN-PORT SECONDS
"""
import argparse
import socket
import struct
import sys
import time


def records(path):
    data = open(path, "rb").read()
    i, out = 0, []
    while i + 10 <= len(data):
        t, n = struct.unpack(">QH", data[i:i + 10])
        if i + 10 + n > len(data):
            raise SystemExit(f"{path}: record at byte {i} is cut short")
        out.append((t / 1e9, data[i + 10:i + 10 + n]))
        i += 10 + n
    if not out:
        raise SystemExit(f"{path}: no records")
    return out


def capture(path, port, seconds):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("0.0.0.0", port))
    s.settimeout(0.5)
    end, n = time.monotonic() + seconds, 0
    with open(path, "wb") as f:
        while time.monotonic() < end:
            try:
                d, _ = s.recvfrom(65535)
            except socket.timeout:
                continue
            f.write(struct.pack(">QH", time.monotonic_ns(), len(d)) + d)
            n += 1
    print(f"captured {n} datagrams into {path}")


def replay(args):
    recs = records(args.recording)
    host, port = args.to.rsplit(":", 1)
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    t0 = recs[0][0] + args.skip
    start = time.monotonic()
    sent = 0
    for t, d in recs:
        rel = t - t0
        if rel < 0:
            continue
        if args.seconds and rel > args.seconds:
            break
        if args.stall_for and rel >= args.stall_at:
            rel += args.stall_for  # everything after the stall comes that much later
        if args.stall_for and args.stall_at <= t - t0 < args.stall_at + args.stall_for:
            continue  # and nothing during it
        wait = start + rel - time.monotonic()
        if wait > 0:
            time.sleep(wait)
        s.sendto(d, (host, int(port)))
        sent += 1
    print(f"replayed {sent} datagrams in {time.monotonic() - start:.1f} s", flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--capture", action="store_true", help="record a live fgfs instead")
    p.add_argument("recording")
    p.add_argument("to", help="HOST:PORT to send to (with --capture: the port to listen on)")
    p.add_argument("seconds_to_capture", nargs="?", type=float, default=60)
    p.add_argument("--from", dest="skip", type=float, default=0, help="start this far in (s)")
    p.add_argument("--seconds", type=float, default=0, help="replay at most this long (s)")
    p.add_argument("--stall-at", type=float, default=0, help="stop sending this far in (s)")
    p.add_argument("--stall-for", type=float, default=0, help="for this long (s)")
    args = p.parse_args()
    if args.capture:
        capture(args.recording, int(args.to), args.seconds_to_capture)
    else:
        replay(args)


if __name__ == "__main__":
    sys.exit(main())
