#!/usr/bin/env python3
"""The servo loop's timing on each motion-base driver, measured on this computer.

Runs motioncue-platform engaged for a while on the simulated base, on the MOOG 6DOF2000E driver
against motioncue-base-emulator over UDP, and on the template driver sending to the emulator's
controller over UDP, and both drivers again sending to a port nobody reads (no emulator beside the
platform on this computer), in turn, and prints a Markdown table: the platform's overruns (its
own count, from its report) and the period of what each driver sent, as the receiving emulator
stamped each frame (p50, p99, max).

Usage: driver_timing.py BUILD_DIR [--seconds S] [--domain N] [--realtime]
"""
import argparse
import csv
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIGS = os.path.join(HERE, "..", "..", "configs", "platform")


def percentile(values, p):
    v = sorted(values)
    if not v:
        return float("nan")
    k = min(len(v) - 1, max(0, int(round(p / 100.0 * (len(v) - 1)))))
    return v[k]


def run_platform(bins, args, seconds, extra):
    cmd = [os.path.join(bins, "motioncue-platform"), "--domain", str(args.domain), "--engage"]
    if args.realtime:
        cmd.append("--realtime")
    p = subprocess.Popen(cmd + extra, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    time.sleep(seconds)
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    m = re.search(r"(\d+) ticks, \d+ commands, \d+ states, (\d+) overruns", out)
    if not m:
        sys.exit("motioncue-platform did not report:\n" + out)
    return int(m.group(1)), int(m.group(2)), out


def periods(times):
    return [1000.0 * (b - a) for a, b in zip(times, times[1:])]


def measure(bins, args, tmp):
    rows = []
    ticks, overruns, _ = run_platform(bins, args, args.seconds, [])
    rows.append(("simulated", ticks, overruns, None))
    emu = os.path.join(bins, "motioncue-base-emulator")

    rec = os.path.join(tmp, "moog.csv")
    base = subprocess.Popen([emu, "--listen", "127.0.0.1:6995", "--engage-s", "3", "--park-s",
                             "1", "--record", rec], stdout=subprocess.DEVNULL)
    time.sleep(0.3)
    ticks, overruns, _ = run_platform(bins, args, args.seconds, [
        "--geometry", os.path.join(CONFIGS, "moog-6dof2000e.yaml"), "--base", "127.0.0.1:6995"])
    base.send_signal(signal.SIGINT)
    base.wait(timeout=30)
    with open(rec) as f:
        t = [float(r["t"]) for r in csv.DictReader(f)
             if r["state"] == "ENGAGED" and r["word"] == "130"]
    rows.append(("moog6dof2000e (60 Hz, UDP)", ticks, overruns, periods(t)))

    rec = os.path.join(tmp, "controller.csv")
    geometry = os.path.join(CONFIGS, "template-arduino-binary.yaml")
    ctl = subprocess.Popen([emu, "--template", geometry, "--listen", "127.0.0.1:6996",
                            "--record", rec], stdout=subprocess.DEVNULL)
    time.sleep(0.3)
    ticks, overruns, _ = run_platform(bins, args, args.seconds, [
        "--geometry", geometry, "--output", "udp:127.0.0.1:6996"])
    ctl.send_signal(signal.SIGINT)
    ctl.wait(timeout=30)
    with open(rec) as f:
        t = [float(r["t"]) for r in csv.DictReader(f) if r["kind"] == "frame"]
    rows.append(("template (100 Hz, UDP)", ticks, overruns, periods(t)))

    # The same drivers sending to a port nobody reads: the servo loop without the receiving
    # emulator beside it on this computer (the base silent, the MOOG driver still sends).
    ticks, overruns, _ = run_platform(bins, args, args.seconds, [
        "--geometry", os.path.join(CONFIGS, "moog-6dof2000e.yaml"), "--base", "127.0.0.1:6997"])
    rows.append(("moog6dof2000e, no receiver", ticks, overruns, None))
    ticks, overruns, _ = run_platform(bins, args, args.seconds, [
        "--geometry", geometry, "--output", "udp:127.0.0.1:6997"])
    rows.append(("template, no receiver", ticks, overruns, None))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build")
    ap.add_argument("--seconds", type=float, default=20)
    ap.add_argument("--rounds", type=int, default=3, help="each driver this many times, in turn")
    ap.add_argument("--domain", type=int, default=98)
    ap.add_argument("--realtime", action="store_true")
    args = ap.parse_args()
    bins = os.path.join(args.build, "services")
    by_driver = {}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.rounds):  # interleaved: the machine's own noise spreads over all
            for name, ticks, overruns, per in measure(bins, args, tmp):
                d = by_driver.setdefault(name, {"ticks": 0, "overruns": [], "periods": None})
                d["ticks"] += ticks
                d["overruns"].append(overruns)
                if per is not None:
                    d["periods"] = (d["periods"] or []) + per
    print("| driver | servo ticks | overruns per %g s run | frame period p50 / p99 / max (ms) |"
          % args.seconds)
    print("|---|---|---|---|")
    for name, d in by_driver.items():
        per = d["periods"]
        sent = "" if per is None else "%.2f / %.2f / %.2f (%d periods)" % (
            percentile(per, 50), percentile(per, 99), max(per), len(per))
        print("| %s | %d | %s | %s |" % (name, d["ticks"], ", ".join(map(str, d["overruns"])),
                                         sent))


if __name__ == "__main__":
    main()
