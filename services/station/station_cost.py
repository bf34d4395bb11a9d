#!/usr/bin/env python3
"""What the browser station costs the chain, measured on this computer.

Runs motioncue-bench (end-to-end latency of the three hops at 500 Hz) in turn without and with a
motioncue-station on the same domain serving two streaming clients (curl reading /api/stream), for
several interleaved rounds, and prints a Markdown table of the chain's p50 and p99 in each, and
the station's own CPU (from /proc, over the steady part of the bench's run) with its two clients.

Usage: station_cost.py BUILD_DIR [--rounds N] [--seconds S] [--domain N] [--realtime]
"""
import argparse
import os
import re
import signal
import subprocess
import time

TICKS = os.sysconf("SC_CLK_TCK")


def cpu_s(pid):
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICKS  # utime + stime


def bench(bins, args, station=None, cpu=None):
    """The chain's p50 and p99; with `station`, its CPU (% of a core) over the steady part of the
    run (from 5 s after the bench starts, its services' discovery over, to 2 s before it ends)
    appended to `cpu`."""
    cmd = [os.path.join(bins, "motioncue-bench"), "--domain", str(args.domain), "--seconds",
           str(args.seconds), "--transports", "udp"]
    if args.realtime:
        cmd.append("--realtime")
    run = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    if station is not None:
        time.sleep(5)
        c0, t0 = cpu_s(station.pid), time.time()
        time.sleep(max(args.seconds - 7, 1))
        cpu.append(100 * (cpu_s(station.pid) - c0) / (time.time() - t0))
    out = run.communicate(timeout=args.seconds + 120)[0]
    m = re.search(r"p50\s+([\d.]+)\s*(µs|us|ms).*?p99\s+([\d.]+)\s*(µs|us|ms)", out, re.S)
    if not m:
        raise SystemExit("motioncue-bench did not report p50/p99:\n" + out)
    scale = lambda v, u: float(v) * (1000 if u == "ms" else 1)
    return scale(m.group(1), m.group(2)), scale(m.group(3), m.group(4))


def with_station(bins, args, port):
    st = subprocess.Popen([os.path.join(bins, "motioncue-station"), "--domain", str(args.domain),
                           "--listen", "127.0.0.1:%d" % port], stdout=subprocess.PIPE, text=True)
    token = None
    for line in st.stdout:
        m = re.search(r"token=([0-9a-f]+)", line)
        if m:
            token = m.group(1)
            break
    clients = [subprocess.Popen(["curl", "-s", "-N", "-H", "Authorization: Bearer " + token,
                                 "http://127.0.0.1:%d/api/stream" % port],
                                stdout=subprocess.DEVNULL) for _ in range(2)]
    time.sleep(1)
    return st, clients


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--seconds", type=float, default=15)
    ap.add_argument("--domain", type=int, default=84)
    ap.add_argument("--realtime", action="store_true")
    args = ap.parse_args()
    bins = os.path.join(args.build, "services")
    rows = {"without": [], "with": []}
    cpu = []
    for k in range(args.rounds):
        rows["without"].append(bench(bins, args))
        st, clients = with_station(bins, args, 28090 + k)
        rows["with"].append(bench(bins, args, st, cpu))
        for c in clients:
            c.terminate()
        st.send_signal(signal.SIGINT)
        st.wait(timeout=20)
    print("| chain, UDP loopback, best effort | p50 (µs) | p99 (µs) |")
    print("|---|---|---|")
    for name, runs in rows.items():
        print("| %s a station and two streaming clients | %s | %s |" % (
            name, ", ".join("%.0f" % r[0] for r in runs), ", ".join("%.0f" % r[1] for r in runs)))
    print()
    print("station CPU with two streaming clients (the bench's steady part): %s %% of a core" %
          ", ".join("%.1f" % c for c in cpu))


if __name__ == "__main__":
    main()
