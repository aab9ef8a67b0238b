#!/usr/bin/env python3
"""Plots the feet of generated paths: a planted walk is a staircase, a glide
is a ramp.

Reads the CSV tracks written by `poise eval --paths --tracks DIR` and draws,
per path, both feet's foot points along the direction of travel over time
with the COM beside them (top), and the feet's heights (bottom); contact
frames (gait_metrics.h: below 2.5 cm in this frame and the next) are thick.

    build/bin/poise eval --paths --tracks build/tracks
    python3 scripts/plot_feet.py build/tracks -o docs/feet      # one PNG per path
    python3 scripts/plot_feet.py build/tracks --only walk_1.2 -o docs/feet
"""
import argparse
import csv
import glob
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_track(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    col = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    return col


def along_travel(track):
    """Distance along the COM's path (m) of the COM and of each foot point:
    the COM's arc length plus the point's offset along the local direction of
    travel (held while the COM stands)."""
    com = np.stack([track["com_x"], track["com_y"]], axis=1)
    step = np.diff(com, axis=0, prepend=com[:1])
    arc = np.cumsum(np.linalg.norm(step, axis=1))
    # Direction of travel: velocity over +-5 frames, held when slow.
    n = len(com)
    direction = np.zeros((n, 2))
    last = np.array([0.0, -1.0])
    for f in range(n):
        a, b = max(0, f - 5), min(n - 1, f + 5)
        v = (com[b] - com[a]) / max(1, b - a) * 30
        if np.linalg.norm(v) > 0.2:
            last = v / np.linalg.norm(v)
        direction[f] = last
    out = {"com": arc}
    for side in ("left", "right"):
        p = np.stack([track[side + "_x"], track[side + "_y"]], axis=1)
        out[side] = arc + np.sum((p - com) * direction, axis=1)
    return out


def plot(track, name, out_path):
    t = track["time"]
    s = along_travel(track)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 5.2), sharex=True,
                                      gridspec_kw={"height_ratios": [3, 1.3]})
    colours = {"left": "tab:blue", "right": "tab:red"}
    top.plot(t, s["com"], color="0.4", lw=1.2, ls="--", label="COM")
    for side in ("left", "right"):
        contact = track[side + "_contact"] > 0.5
        top.plot(t, s[side], color=colours[side], lw=0.9, label=side + " foot")
        top.plot(t, np.where(contact, s[side], np.nan), color=colours[side], lw=3.0)
        bottom.plot(t, 100 * track[side + "_z"], color=colours[side], lw=0.9)
    bottom.axhline(2.5, color="0.6", lw=0.7, ls=":")
    top.set_ylabel("along travel (m)")
    bottom.set_ylabel("height (cm)")
    bottom.set_xlabel("time (s)")
    top.set_title("%s: foot points along the direction of travel (thick: in contact)" % name)
    top.legend(loc="upper left", fontsize=8)
    top.grid(alpha=0.3)
    bottom.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_path, dpi=90)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("tracks", help="folder of NAME.csv tracks")
    parser.add_argument("-o", "--output", required=True, help="folder for NAME.png")
    parser.add_argument("--only", nargs="*", help="path names to plot (default: all)")
    args = parser.parse_args()
    os.makedirs(args.output, exist_ok=True)
    files = sorted(glob.glob(os.path.join(args.tracks, "*.csv")))
    if not files:
        raise SystemExit("no .csv tracks in %s: run poise eval --paths --tracks %s"
                         % (args.tracks, args.tracks))
    for path in files:
        name = os.path.splitext(os.path.basename(path))[0]
        if args.only and name not in args.only:
            continue
        out = os.path.join(args.output, name + ".png")
        plot(read_track(path), name, out)
        print("wrote", out)


if __name__ == "__main__":
    main()
