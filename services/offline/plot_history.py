#!/usr/bin/env python3
"""Time histories like the paper's Figures 6 and 7, from an offline run's CSV
(motioncue-offline --geometry ... --output RUN.csv) or a recording directory (motioncue-suite
--out DIR, motioncue-record --out DIR). One PNG: per axis, the aircraft's specific force and
angular rate against the simulator's at the pilot's head; the platform's excursion against the
base's single-axis reach; the actuator lengths against the stroke; the adaptive P values; the
flight phase flags and the parameter-set switches (recordings).

usage: plot_history.py RUN.csv|DIR --geometry G.yaml [--offline BIN] [--out FILE.png]
"""
import argparse
import csv
import os
import re
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

DEG = 180.0 / 3.141592653589793


def table(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for k in (rows[0].keys() if rows else []):
        try:
            cols[k] = [float(r[k]) for r in rows]
        except ValueError:
            pass
    return cols


def load(source):
    """The columns by name. A recording's topics are joined on their sample time t."""
    if os.path.isfile(source):
        return table(source), {}
    data = {}
    motion = table(os.path.join(source, "aircraft_motion.csv"))
    pose = table(os.path.join(source, "platform_pose.csv"))
    data.update({k: motion[k] for k in ("fx", "fy", "fz", "p", "q", "r")})
    data["t"] = motion["t"]
    by_t = {t: i for i, t in enumerate(pose["t"])}
    idx = [by_t.get(t) for t in motion["t"]]
    keep = [i for i, j in enumerate(idx) if j is not None]
    data = {k: [v[i] for i in keep] for k, v in data.items()}
    for k, v in pose.items():
        if k in ("seq", "t", "origin_ns", "stamp_ns"):
            continue
        data[k] = [v[idx[i]] for i in keep]
    extra = {}
    cmd_path = os.path.join(source, "actuator_command.csv")
    if os.path.exists(cmd_path):
        extra["command"] = table(cmd_path)
    for name in ("flight_phase", "param_status"):
        p = os.path.join(source, name + ".csv")
        if os.path.exists(p):
            extra[name] = table(p)
    return data, extra


def geometry(path, offline):
    g = yaml.safe_load(open(path))
    stroke = (g["actuator"]["min_length_m"], g["actuator"]["max_length_m"])
    reach = {}
    out = subprocess.run([offline, "--workspace", "--geometry", path], capture_output=True,
                         text=True, check=True).stdout
    for m in re.finditer(r"^\s+(\w+)\s+\+([\d.]+) / -([\d.]+) (m|deg)", out, re.M):
        reach[m.group(1)] = (float(m.group(2)), float(m.group(3)))
    return stroke, reach


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("source")
    ap.add_argument("--geometry", required=True)
    ap.add_argument("--offline", default="motioncue-offline")
    ap.add_argument("--out")
    a = ap.parse_args()
    d, extra = load(a.source)
    stroke, reach = geometry(a.geometry, a.offline)
    t = d["t"]
    fig, ax = plt.subplots(5, 2, figsize=(14, 17), sharex=True)
    for i, (axis, name) in enumerate((("x", "surge"), ("y", "sway"), ("z", "heave"))):
        p = ax[i][0]
        p.plot(t, d["f" + axis], label="aircraft f" + axis, color="k", lw=1)
        p.plot(t, d["fp" + axis], label="simulator, pilot's head", color="C0", lw=1)
        p.set_ylabel(name + " specific force (m/s²)")
        p.legend(fontsize=8, loc="upper right")
    for i, (rate, w, name) in enumerate((("p", "wx", "roll"), ("q", "wy", "pitch"),
                                        ("r", "wz", "yaw"))):
        p = ax[i][1]
        p.plot(t, [v * DEG for v in d[rate]], label="aircraft " + rate, color="k", lw=1)
        p.plot(t, [v * DEG for v in d[w]], label="simulator", color="C1", lw=1)
        p.set_ylabel(name + " rate (deg/s)")
        p.legend(fontsize=8, loc="upper right")
    p = ax[3][0]
    for k, name, c in (("sx", "surge", "C0"), ("sy", "sway", "C1"), ("sz", "heave", "C2")):
        p.plot(t, d[k], label=name, color=c, lw=1)
        if name in reach:
            p.axhline(reach[name][0], color=c, ls=":", lw=0.8)
            p.axhline(-reach[name][1], color=c, ls=":", lw=0.8)
    p.set_ylabel("excursion (m); dotted: reach")
    p.legend(fontsize=8, loc="upper right")
    p = ax[3][1]
    if "l1" in d or "command" in extra:
        src = d if "l1" in d else extra["command"]
        ts = t if "l1" in d else src["t"]
        for k in range(1, 7):
            p.plot(ts, src["l%d" % k], lw=0.8, label="l%d" % k)
        for s in stroke:
            p.axhline(s, color="r", ls="--", lw=0.8)
        p.set_ylabel("actuator length (m); dashed: stroke")
        p.legend(fontsize=7, ncol=6, loc="upper right")
    else:
        p.text(0.5, 0.5, "no actuator lengths (offline run without --geometry)",
               ha="center", transform=p.transAxes)
    p = ax[4][0]
    for k in ("P_x1", "P_x2", "P_x3", "P_x4", "P_y1", "P_y2", "P_y3", "P_y4", "P_z1", "P_z4"):
        if k in d:
            p.plot(t, d[k], lw=0.8, label=k)
    p.set_ylabel("adaptive P (-, 1/s², 1/s)")
    p.set_xlabel("t (s)")
    p.legend(fontsize=7, ncol=5, loc="upper right")
    p = ax[4][1]
    if "flight_phase" in extra:
        fp = extra["flight_phase"]
        p.step(fp["t"], fp["on_ground"], where="post", label="on ground")
        p.step(fp["t"], [v + 1.2 for v in fp["touchdown"]], where="post", label="touchdown")
        p.step(fp["t"], [v + 2.4 for v in fp["turbulence"]], where="post", label="turbulence")
        p.step(fp["t"], [v + 3.6 for v in fp["frozen"]], where="post", label="frozen")
    elif "on_ground" in d:
        p.step(t, d["on_ground"], where="post", label="on ground")
    if "param_status" in extra:
        ps = extra["param_status"]
        rev = ps["target_revision"]
        for i in range(1, len(rev)):
            if rev[i] != rev[i - 1]:
                p.axvline(ps["t"][i], color="k", ls="--", lw=0.8)
        p.step(ps["t"], [v - 1.2 for v in ps["rate_limiting"]], where="post",
               label="rate limiting (dashed: set switches)")
    p.set_ylabel("flags (offset)")
    p.set_xlabel("t (s)")
    p.legend(fontsize=8, loc="upper right")
    for row in ax:
        for p in row:
            p.grid(True, alpha=0.3)
    fig.suptitle("motioncue time histories: " + a.source)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    out = a.out or (os.path.join(a.source, "history.png") if os.path.isdir(a.source)
                    else os.path.splitext(a.source)[0] + ".png")
    fig.savefig(out, dpi=90)
    print("plot: " + out)


if __name__ == "__main__":
    main()
