#!/usr/bin/env python3
"""Bode-style plots of motioncue-omct's results: DIR/omct_direct.png (tests 1-6) and
DIR/omct_cross.png (tests 7-10), gain and phase against frequency. A point where a limit acted
is drawn open; with DIR/omct_washout.csv, the washout's own response is drawn dashed beside.

usage: plot_omct.py DIR [TITLE]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    tests = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t = tests.setdefault(int(row["test"]), {"label": "", "points": []})
            t["label"] = "%s: %s to %s" % (row["test"], row["input"], row["output"])
            t["points"].append((float(row["frequency_rad_s"]), float(row["gain"]),
                                float(row["phase_deg"]), row["limited"] == "1"))
    return tests


def unwrapped(points):
    """The points by frequency, their phases unwrapped (no jump of more than 180 deg) from the
    highest frequency down, where the phase is taken in (-180, 180]."""
    out, last = [], None
    for w, g, ph, lim in sorted(points, reverse=True):
        if last is not None:
            while ph - last > 180:
                ph -= 360
            while ph - last < -180:
                ph += 360
        out.append((w, g, ph, lim))
        last = ph
    return out[::-1]


def plot(tests, washout, numbers, title, path):
    fig, (ax_g, ax_p) = plt.subplots(2, 1, figsize=(9, 8), sharex=True)
    for i, n in enumerate(numbers):
        if n not in tests:
            continue
        colour = "C%d" % i
        pts = unwrapped(tests[n]["points"])
        w = [p[0] for p in pts]
        ax_g.loglog(w, [p[1] for p in pts], "-", color=colour, label=tests[n]["label"])
        ax_p.semilogx(w, [p[2] for p in pts], "-", color=colour)
        for p in pts:
            face = "none" if p[3] else colour
            ax_g.plot(p[0], p[1], "o", color=colour, markerfacecolor=face, markersize=5)
            ax_p.plot(p[0], p[2], "o", color=colour, markerfacecolor=face, markersize=5)
        if washout and n in washout:
            wp = unwrapped(washout[n]["points"])
            ax_g.loglog([p[0] for p in wp], [p[1] for p in wp], "--", color=colour, alpha=0.7)
            ax_p.semilogx([p[0] for p in wp], [p[2] for p in wp], "--", color=colour, alpha=0.7)
    ax_g.set_ylabel("gain (-, log)")
    ax_g.set_title(title)
    ax_g.grid(True, which="both", alpha=0.3)
    ax_g.legend(fontsize=8)
    ax_p.set_ylabel("phase (deg)")
    ax_p.set_xlabel("frequency (rad/s)")
    lo, hi = ax_p.get_ylim()
    ax_p.set_yticks(range(int(lo // 45) * 45, int(hi // 45 + 1) * 45 + 1, 45))
    ax_p.grid(True, which="both", alpha=0.3)
    note = "filled: no limit acted; open: a limit acted"
    if washout:
        note += "; dashed: the washout alone"
    fig.text(0.01, 0.005, note, fontsize=8)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    name = sys.argv[2] if len(sys.argv) > 2 else ""
    tests = read(os.path.join(out, "omct.csv"))
    wpath = os.path.join(out, "omct_washout.csv")
    washout = read(wpath) if os.path.exists(wpath) else None
    plot(tests, washout, [1, 2, 3, 4, 5, 6], "OMCT direct responses %s" % name,
         os.path.join(out, "omct_direct.png"))
    plot(tests, washout, [7, 8, 9, 10], "OMCT cross-coupling %s" % name,
         os.path.join(out, "omct_cross.png"))
    print("plots: %s, %s" % (os.path.join(out, "omct_direct.png"),
                             os.path.join(out, "omct_cross.png")))


if __name__ == "__main__":
    main()
