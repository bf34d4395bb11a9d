#!/usr/bin/env python3
"""The intensity sweep: how hard each parameter set can be pushed before the base limits, and how
strong and well shaped its cues are there. Every set flies every input through the chain as
deployed (motioncue-offline with the geometry and --base: the washout stage, the actuator stage
and the base over the simulated driver) at intensities from 0.25 to 4 times the input's, on a
log scale, and the headroom (the smallest intensity at which any limit acts) is found by
bisection to 2%. Both cores are used (a process per run).

A limit acts when, in any step: the washout's own limit of the scaled specific force or angular
rate, or its tilt-rate limit; the actuator block's soft map, speed or acceleration limit; the
base's brake envelope, its clamp to the stroke, or a fault.

Per set and input it writes (DIR/sweep.csv, DIR/headroom.csv, DIR/sweep.md, DIR/sweep_*.png):
 - headroom: the smallest factor at which a limit acts ("<0.25" or ">4" outside the sweep);
 - cue strength at 1x and at the headroom: the RMS of the simulator's cue at the pilot's head
   over the aircraft's, on the input's main axes (those with an aircraft RMS of at least a
   tenth of the largest of its kind);
 - shape: their correlation coefficient;
 - false cues: time with a specific force of the wrong sign, and with a tilt felt as a rotation.

usage: sweep.py --bin BUILD/services --out DIR [--configs DIR] [--sets A,B] [--inputs A,B]
                [--points N] [--flightgear RECORDING.fgrec]
"""
import argparse
import csv
import math
import os
import re
import struct
import subprocess
from multiprocessing import Pool

AXES = ["x", "y", "z", "p", "q", "r"]
LO, HI, TOLERANCE = 0.25, 4.0, 1.02


def parse(out):
    """The offline runner's summary: limits acted, strengths, shapes, false cues."""
    r = {}
    num = lambda pattern, line: int(re.search(pattern, line).group(1))  # noqa: E731
    for line in out.splitlines():
        w = line.split()
        if line.startswith("  aircraft rms"):
            r["rms"] = [float(v) for v in w[2:8]]
        elif line.startswith("  cue strength"):
            r["strength"] = [float(v) for v in w[2:8]]
        elif line.startswith("  cue shape"):
            r["shape"] = [float(v) for v in w[2:8]]
        elif line.startswith("  false cues"):
            r["wrong_sign_s"], r["tilt_felt_s"] = [float(v) for v in re.findall(r"([\d.]+) s", line)]
        elif line.startswith("  washout limits"):
            r["washout_limited"] = sum(int(v) for v in re.findall(r"\d+", line))
        elif line.startswith("  actuators"):
            r["actuators_limited"] = num(r"acted in (\d+)", line)
        elif line.startswith("  base:"):
            r["base_limited"] = (num(r"brake overrides (\d+)", line) +
                                 num(r"setpoint clips (\d+)", line) + num(r"faults (\d+)", line))
    # Any limit: the washout's own too. The base's: the actuator block's and the base's safety.
    r["which"] = " ".join(n for n, v in (("washout", r["washout_limited"]),
                                          ("actuators", r["actuators_limited"]),
                                          ("base", r["base_limited"])) if v > 0) or "-"
    r["base_hit"] = r["actuators_limited"] + r["base_limited"] > 0
    r["limited"] = r["base_hit"] or r["washout_limited"] > 0
    return r


def fly(job):
    """One run: (offline, input option, input, params, geometry, factor) -> parsed summary."""
    offline, opt, src, params, geometry, k = job
    cmd = [offline, opt, src, "--params", params, "--geometry", geometry, "--base",
           "--intensity", "%.9g" % k, "--output", os.devnull]
    if opt == "--input":
        cmd += ["--rate", "500"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("failed: %s\n%s%s" % (" ".join(cmd), p.stdout, p.stderr))
    return parse(p.stdout)


def flightgear_track(recording, out):
    """A recording of fgfs datagrams (motioncue's protocol) as an offline track: its sim time
    from the first moving frame, resampled onto a 100 Hz grid (the runner takes it to 500)."""
    data = open(recording, "rb").read()
    rows, i = [], 0
    while i + 10 <= len(data):
        n = struct.unpack(">H", data[i + 8:i + 10])[0]
        d = data[i + 10:i + 10 + n]
        i += 10 + n
        if n != 132:
            continue
        v = struct.unpack(">13d6iI", d)
        if v[0] > 0 and (not rows or v[0] > rows[-1][0]):
            rows.append((v[0], [a * 0.3048 for a in v[1:4]], list(v[4:7])))
    t0, dt = rows[0][0], 0.01
    with open(out, "w") as f:
        f.write("t,fx,fy,fz,p,q,r\n")
        j, t = 0, 0.0
        while t0 + t <= rows[-1][0]:
            while rows[j + 1][0] < t0 + t:
                j += 1
            a, b = rows[j], rows[j + 1]
            u = (t0 + t - a[0]) / (b[0] - a[0])
            vals = [a[1][k] + u * (b[1][k] - a[1][k]) for k in range(3)] + \
                   [a[2][k] + u * (b[2][k] - a[2][k]) for k in range(3)]
            f.write("%.6f," % t + ",".join("%.9g" % x for x in vals) + "\n")
            t = round(t + dt, 9)


def main_axes(rms):
    f, w = rms[:3], rms[3:]
    return ([i for i in range(3) if f[i] > 0 and f[i] >= 0.1 * max(f)] +
            [3 + i for i in range(3) if w[i] > 0 and w[i] >= 0.1 * max(w)])


def summary(r, axes):
    s = sum(r["strength"][a] for a in axes) / len(axes)
    c = sum(r["shape"][a] for a in axes) / len(axes)
    return s, c


def headroom(pool, base_job, grid, key):
    """The smallest factor at which a limit (r[key]) acts, to 2%, from the grid's runs."""
    first = next((i for i, (k, r) in enumerate(grid) if r[key]), None)
    if first is None:
        return None, ">%g" % HI
    if first == 0:
        return grid[0], "<%g" % LO
    lo, hi = grid[first - 1][0], grid[first][0]
    hit = grid[first]
    while hi / lo > TOLERANCE:
        ks = [lo * (hi / lo) ** (j / 3.0) for j in (1, 2)]  # two at a time: both cores
        rs = pool.map(fly, [base_job + (k,) for k in ks])
        for k, r in zip(ks, rs):
            if r[key]:
                hi, hit = k, (k, r)
                break
            lo = k
    return hit, "%.3f" % hit[0]


def plot(out, name, series, headrooms):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for s, pts in sorted(series.items()):
        ks = [p[0] for p in pts]
        line, = a1.plot(ks, [p[1] for p in pts], label=s, lw=1.2)
        a2.plot(ks, [p[2] for p in pts], lw=1.2, color=line.get_color())
        h = headrooms.get(s)
        if h is not None:
            a1.plot([h[0]], [h[1]], "o", color=line.get_color(), ms=5)
            a2.plot([h[0]], [h[2]], "o", color=line.get_color(), ms=5)
    for a, t in ((a1, "cue strength (RMS at the head / aircraft)"),
                 (a2, "shape (correlation)")):
        a.set_xscale("log")
        a.set_xlabel("intensity (times the input)")
        a.set_title(t)
        a.grid(True, which="both", alpha=0.3)
    a1.legend(fontsize=7, ncol=2)
    fig.suptitle("%s: the dot is each set's headroom (a limit first acts)" % name)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sweep_%s.png" % name), dpi=90)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True, help="the build's services directory")
    ap.add_argument("--out", required=True)
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--configs", default=os.path.join(here, "..", "..", "configs"))
    ap.add_argument("--geometry", help="default: configs/platform/default.yaml")
    ap.add_argument("--sets", help="comma-separated (default: every shipped set)")
    ap.add_argument("--inputs", help="comma-separated (default: every input)")
    ap.add_argument("--points", type=int, default=13, help="intensities on the grid")
    ap.add_argument("--flightgear", help="a recording of fgfs datagrams, flown as an input too")
    ap.add_argument("--no-plot", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    offline = os.path.join(a.bin, "offline", "motioncue-offline")
    geometry = a.geometry or os.path.join(a.configs, "platform", "default.yaml")
    wdir = os.path.join(a.configs, "washout")
    sets = a.sets.split(",") if a.sets else sorted(
        os.path.splitext(f)[0] for f in os.listdir(wdir) if f.endswith(".yaml"))
    listed = subprocess.run([offline, "--list-scenarios"], capture_output=True, text=True).stdout
    inputs = [("--scenario", line.split()[0], line.split()[0]) for line in listed.splitlines()]
    inputs += [("--flight-scenario", os.path.join(a.configs, "scenarios", s + ".yaml"), s)
               for s in ("turn-entries", "pushover-pullup")]
    if a.flightgear:
        track = os.path.join(a.out, "flightgear-track.csv")
        flightgear_track(a.flightgear, track)
        inputs.append(("--input", track, "flightgear"))
    if a.inputs:
        inputs = [i for i in inputs if i[2] in a.inputs.split(",")]
    factors = [LO * (HI / LO) ** (j / (a.points - 1)) for j in range(a.points)]
    rows, heads, edges = [], [], {}
    with Pool(2) as pool:
        for opt, src, name in inputs:
            series, marks = {}, {}
            for s in sets:
                base_job = (offline, opt, src, os.path.join(wdir, s + ".yaml"), geometry)
                grid = list(zip(factors, pool.map(fly, [base_job + (k,) for k in factors])))
                axes = main_axes(grid[0][1]["rms"])
                one = min(grid, key=lambda g: abs(math.log(g[0])))[1]
                hit, head = headroom(pool, base_job, grid, "base_hit")
                _, any_head = headroom(pool, base_job, grid, "limited")
                series[s] = [(k,) + summary(r, axes) for k, r in grid]
                for k, r in grid:
                    rows.append([name, s, "%.4f" % k, int(r["limited"]), int(r["base_hit"])] +
                                ["%.4f" % v for v in r["strength"] + r["shape"]] +
                                ["%.3f" % r["wrong_sign_s"], "%.3f" % r["tilt_felt_s"]])
                s1, c1 = summary(one, axes)
                # The cue each set gives at the edge of the base's envelope (or at 4x, when it
                # has no limit there): headroom x strength, in units of the input's 1x RMS.
                edge_k, edge_r = hit if hit else grid[-1]
                edges.setdefault(name, []).append((s, edge_k * summary(edge_r, axes)[0],
                                                   hit is not None))
                sh, ch = summary(hit[1], axes) if hit else (float("nan"), float("nan"))
                if hit:
                    marks[s] = (hit[0], sh, ch)
                heads.append([name, s, head, hit[1]["which"] if hit else "-", any_head,
                              "%.3f" % s1, "%.3f" % c1, "%.3f" % sh, "%.3f" % ch,
                              "%.3f" % one["wrong_sign_s"], "%.3f" % one["tilt_felt_s"],
                              " ".join(AXES[i] for i in axes)] +
                             ["%.4f" % v for v in one["strength"] + one["shape"]] +
                             (["%.4f" % v for v in hit[1]["strength"] + hit[1]["shape"]]
                              if hit else [""] * 12))
            if not a.no_plot:
                plot(a.out, name, series, marks)
    with open(os.path.join(a.out, "sweep.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["input", "set", "factor", "limited", "base_limited"] + ["strength_" + x for x in AXES] +
                   ["shape_" + x for x in AXES] + ["wrong_sign_s", "tilt_felt_s"])
        w.writerows(rows)
    hdr = ["input", "set", "base headroom", "limits acting there", "any-limit headroom",
           "strength_1x", "shape_1x", "strength_at_headroom",
           "shape_at_headroom", "wrong_sign_s_1x", "tilt_felt_s_1x", "main_axes"]
    per_axis = ([k + "_" + x + "_1x" for k in ("strength", "shape") for x in AXES] +
                [k + "_" + x + "_at_headroom" for k in ("strength", "shape") for x in AXES])
    with open(os.path.join(a.out, "headroom.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(hdr + per_axis)  # per axis too: at 1x and at the headroom
        w.writerows(heads)
    with open(os.path.join(a.out, "sweep.md"), "w") as f:
        f.write("| " + " | ".join(hdr) + " |\n|" + "---|" * len(hdr) + "\n")
        for h in heads:
            f.write("| " + " | ".join(h[:len(hdr)]) + " |\n")
    with open(os.path.join(a.out, "sweep.md"), "a") as f:
        f.write("\n## The sets ranked by the cue they give at the edge of the base's envelope\n\n"
                "Headroom x strength there (units of the input's 1x RMS); * : no base limit "
                "within 4x (the cue at 4x). The mean rank is over the inputs.\n\n")
        ranks = {}
        f.write("| input | " + " | ".join(str(i + 1) for i in range(len(sets))) + " |\n|" +
                "---|" * (len(sets) + 1) + "\n")
        for name, es in edges.items():
            es = sorted(es, key=lambda e: -e[1])
            for i, e in enumerate(es):
                ranks.setdefault(e[0], []).append(i + 1)
            f.write("| %s | " % name + " | ".join("%s %.3f%s" % (e[0], e[1], "" if e[2] else "*")
                                                 for e in es) + " |\n")
        f.write("\n| set | mean rank |\n|---|---|\n")
        for sname, rs in sorted(ranks.items(), key=lambda kv: sum(kv[1]) / len(kv[1])):
            f.write("| %s | %.1f |\n" % (sname, sum(rs) / len(rs)))
    print("sweep: %d sets x %d inputs, %d grid runs; %s" % (len(sets), len(inputs), len(rows),
                                                            os.path.join(a.out, "sweep.md")))


if __name__ == "__main__":
    main()
