#!/usr/bin/python3
"""Per-group envelope figures for docs/results.md from `poise eval --envelope --json`.

    scripts/envelope_groups.py docs/envelope/after.json

One Markdown row per group of cells: cells passing; the median and the worst,
over the group's cells, of each cell's worst-window skating; the lowest swing
clearance; the worst share of moving frames with both feet up (walks) or the
least flight share (runs); the worst COM error.
"""

import json
import statistics
import sys

GROUPS = [
    ("straight walks 8 s", "straight", "walk", 8),
    ("straight walks 60 s", "straight", "walk", 60),
    ("circle 3 m walks", "circle_3m", "walk", None),
    ("circle 1.5 m walks", "circle_1.5m", "walk", None),
    ("sidesteps", "sidestep", "walk", None),
    ("backward walks", "backward", "walk", None),
    ("straight runs 8 s", "straight", "run", 8),
    ("straight runs 60 s", "straight", "run", 60),
    ("circle 3 m runs", "circle_3m", "run", None),
]


def main():
    cells = json.load(open(sys.argv[1]))
    for name, shape, kind, hold in GROUPS:
        group = [c for c in cells if c["shape"] == shape and c["kind"] == kind
                 and (hold is None or c["hold_s"] == hold)]
        windows = [w for c in group for w in c["windows"]]
        worst = [max(w["skating_cm_s"] or 0 for w in c["windows"]) for c in group]
        clearance = min(w["swing_clearance_cm"] for w in windows
                        if w["swing_clearance_cm"] is not None)
        up = [w["both_feet_up_fraction"] for w in windows]
        feet = "flight %.2f" % min(up) if kind == "run" else "%.2f" % max(up)
        print("| %s | %d of %d | %.1f, %.1f | %.1f | %s | %.2f |" % (
            name, sum(c["pass"] for c in group), len(group), statistics.median(worst),
            max(worst), clearance, feet, max(w["com_max_cm"] for w in windows)))


if __name__ == "__main__":
    main()
