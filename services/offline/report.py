#!/usr/bin/env python3
"""The paper's comparison, measured: every shipped parameter set on the paper's idealised inputs
and the 747-like manoeuvres, offline (motioncue-offline with the default base), and the OMCT
gain and phase of each set at 1 rad/s (motioncue-omct). Writes DIR/report.md with its plots
(DIR/*.png, python3-matplotlib) and DIR/metrics.csv.

Per set and input: peak excursion per axis (m, deg), time in soft limiting (s: steps in which
any limit of the actuator block acted), RMS error of the pilot's specific force and angular
rate against the aircraft's (per axis, m/s^2 and deg/s), and false cues: time with a specific
force of the wrong sign (the aircraft's above 0.3 m/s^2 one way, the simulator's above 0.3 m/s^2
the other, surge and sway), and time with the simulator's roll or pitch rate above 3 deg/s while
the aircraft's is below 1 deg/s (a tilt felt as a rotation).

usage: report.py --bin BUILD/services --out DIR [--configs CONFIGS]
"""
import argparse
import csv
import glob
import math
import os
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DEG = 180.0 / math.pi
WRONG_SIGN = 0.3  # m/s^2
TILT_FELT = 3.0   # deg/s: the usual roll and pitch rate threshold (counted 0.01 above it, so that
                  # a tilt held at a 3 deg/s limit is not)
STILL = 1.0       # deg/s: the aircraft's rate below this


def columns(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = next(r)
        data = {h: [] for h in head}
        for row in r:
            for h, v in zip(head, row):
                data[h].append(float(v))
    return data


def metrics(d):
    t = d["t"]
    dt = t[1] - t[0]
    m = {}
    for k, name in (("sx", "x"), ("sy", "y"), ("sz", "z")):
        m["peak_" + name + "_m"] = max(abs(v) for v in d[k])
    for k in ("roll", "pitch", "yaw"):
        m["peak_" + k + "_deg"] = max(abs(v) for v in d[k]) * DEG
    m["limited_s"] = sum(1 for v in d["limited"] if v != 0) * dt
    for a, p in (("fx", "fpx"), ("fy", "fpy"), ("fz", "fpz")):
        m["rms_" + a] = math.sqrt(sum((x - y) ** 2 for x, y in zip(d[a], d[p])) / len(t))
    for a, w in (("p", "wx"), ("q", "wy"), ("r", "wz")):
        m["rms_" + a + "_dps"] = DEG * math.sqrt(sum((x - y) ** 2 for x, y in zip(d[a], d[w]))
                                                 / len(t))
    wrong = 0
    for a, p in (("fx", "fpx"), ("fy", "fpy")):
        wrong += sum(1 for x, y in zip(d[a], d[p])
                     if (x > WRONG_SIGN and y < -WRONG_SIGN) or (x < -WRONG_SIGN and y > WRONG_SIGN))
    m["wrong_sign_s"] = wrong * dt
    felt = 0
    for a, w in (("p", "wx"), ("q", "wy")):
        felt += sum(1 for x, y in zip(d[a], d[w])
                    if abs(y) * DEG > TILT_FELT + 0.01 and abs(x) * DEG < STILL)
    m["tilt_felt_s"] = felt * dt
    return m


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("failed: %s\n%s%s" % (" ".join(cmd), r.stdout, r.stderr))
    return r.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True, help="the build's services directory")
    ap.add_argument("--out", required=True)
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--configs", default=os.path.join(here, "..", "..", "configs"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    offline = os.path.join(a.bin, "offline", "motioncue-offline")
    omct = os.path.join(a.bin, "offline", "motioncue-omct")
    geometry = os.path.join(a.configs, "platform", "default.yaml")
    sets = sorted(os.path.splitext(os.path.basename(p))[0]
                  for p in glob.glob(os.path.join(a.configs, "washout", "*.yaml")))
    builtin = [line.split()[0] for line in run([offline, "--list-scenarios"]).splitlines()]
    inputs = [("--scenario", s, s) for s in builtin] + [
        ("--flight-scenario", os.path.join(a.configs, "scenarios", s + ".yaml"), s)
        for s in ("turn-entries", "pushover-pullup")]
    rows = []
    for s in sets:
        params = os.path.join(a.configs, "washout", s + ".yaml")
        for opt, src, name in inputs:
            out = os.path.join(a.out, "run.csv")
            run([offline, opt, src, "--params", params, "--geometry", geometry, "--output", out])
            m = metrics(columns(out))
            m.update(set=s, input=name)
            rows.append(m)
        od = os.path.join(a.out, "omct_" + s)
        run([omct, "--params", params, "--output", od, "--frequency", "1", "--no-plot"])
        with open(os.path.join(od, "omct.csv"), newline="") as f:
            for r in csv.DictReader(f):
                rows.append({"set": s, "input": "omct", "test": int(r["test"]),
                             "gain": float(r["gain"]), "phase": float(r["phase_deg"])})
    os.remove(os.path.join(a.out, "run.csv"))
    keys = ["peak_x_m", "peak_y_m", "peak_z_m", "peak_roll_deg", "peak_pitch_deg", "peak_yaw_deg",
            "limited_s", "rms_fx", "rms_fy", "rms_fz", "rms_p_dps", "rms_q_dps", "rms_r_dps",
            "wrong_sign_s", "tilt_felt_s"]
    with open(os.path.join(a.out, "metrics.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["set", "input"] + keys)
        for r in rows:
            if r["input"] != "omct":
                w.writerow([r["set"], r["input"]] + ["%.4g" % r[k] for k in keys])

    names = [i[2] for i in inputs]
    md = ["# The paper's comparison, measured", "",
          "Generated by `services/offline/report.py` (every set in configs/washout/ on the "
          "offline chain with the default base; OMCT at 1 rad/s with configs/evaluation/omct.yaml)."
          " Definitions in the script's header.", ""]
    # Plots: per input, the RMS specific-force error and the peak surge/sway excursion per set.
    for metric, label, fname in (("rms_f", "RMS specific-force error, x+y+z (m/s²)", "rms_force"),
                                 ("peak_xy", "peak surge and sway excursion (m)", "peak_xy"),
                                 ("rms_w", "RMS angular-rate error, p+q+r (deg/s)", "rms_rate")):
        fig, ax = plt.subplots(figsize=(11, 4.5))
        width = 0.8 / len(names)
        for j, n in enumerate(names):
            vals = []
            for s in sets:
                r = next(x for x in rows if x["set"] == s and x["input"] == n)
                if metric == "rms_f":
                    vals.append(math.sqrt(r["rms_fx"] ** 2 + r["rms_fy"] ** 2 + r["rms_fz"] ** 2))
                elif metric == "rms_w":
                    vals.append(math.sqrt(r["rms_p_dps"] ** 2 + r["rms_q_dps"] ** 2 +
                                          r["rms_r_dps"] ** 2))
                else:
                    vals.append(max(r["peak_x_m"], r["peak_y_m"]))
            ax.bar([i + j * width for i in range(len(sets))], vals, width, label=n)
        ax.set_xticks([i + 0.4 - width / 2 for i in range(len(sets))])
        ax.set_xticklabels(sets, rotation=45)
        ax.set_ylabel(label)
        ax.legend(fontsize=7, ncol=3)
        ax.grid(True, axis="y", alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, fname + ".png"), dpi=90)
        plt.close(fig)
        md += ["![%s](%s.png)" % (label, fname), ""]
    for n in names:
        md += ["## " + n, "",
               "| set | peak x, y, z (m) | peak roll, pitch, yaw (deg) | limited (s) | "
               "RMS f x, y, z (m/s²) | RMS p, q, r (deg/s) | wrong sign (s) | tilt felt (s) |",
               "|---|---|---|---|---|---|---|---|"]
        for s in sets:
            r = next(x for x in rows if x["set"] == s and x["input"] == n)
            md.append("| %s | %.3f, %.3f, %.3f | %.2f, %.2f, %.2f | %.2f | %.3f, %.3f, %.3f | "
                      "%.2f, %.2f, %.2f | %.2f | %.2f |" % (
                          s, r["peak_x_m"], r["peak_y_m"], r["peak_z_m"], r["peak_roll_deg"],
                          r["peak_pitch_deg"], r["peak_yaw_deg"], r["limited_s"], r["rms_fx"],
                          r["rms_fy"], r["rms_fz"], r["rms_p_dps"], r["rms_q_dps"],
                          r["rms_r_dps"], r["wrong_sign_s"], r["tilt_felt_s"]))
        md.append("")
    md += ["## OMCT at 1 rad/s (achieved motion): gain / phase (deg)", "",
           "| set | " + " | ".join(str(k) for k in range(1, 11)) + " |",
           "|---|" + "---|" * 10]
    for s in sets:
        cells = []
        for k in range(1, 11):
            r = next(x for x in rows if x["set"] == s and x["input"] == "omct" and x["test"] == k)
            cells.append("%.3f / %+.0f" % (r["gain"], r["phase"]))
        md.append("| %s | %s |" % (s, " | ".join(cells)))
    md.append("")
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(md))
    print("report: " + os.path.join(a.out, "report.md"))


if __name__ == "__main__":
    main()
