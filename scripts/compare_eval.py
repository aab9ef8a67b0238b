#!/usr/bin/python3
"""Per-category comparison tables from `poise eval --json` output.

    scripts/compare_eval.py docs/eval_heldout.json [SETTING]

Prints a markdown table per setting (autoregressive by default): for each
category, frame-weighted means of joint-angle error, position error and COM
tracking (mean, and max over clips) for every method in the file.
"""

import collections
import json
import sys


def main():
    path = sys.argv[1]
    setting = sys.argv[2] if len(sys.argv) > 2 else "autoregressive"
    scores = [s for s in json.load(open(path)) if s["setting"] == setting]
    methods = sorted({s["method"] for s in scores})
    table = collections.defaultdict(lambda: collections.defaultdict(float))
    for s in scores:
        for key in (s["category"], "(all)"):
            row = table[(key, s["method"])]
            row["frames"] += s["frames"]
            row["clips"] += 1
            for metric in ("joint_angle_deg", "position_cm", "com_mean_cm", "foot_skating_cm_s",
                           "jerk"):
                row[metric] += s["frames"] * s[metric]
            row["com_max_cm"] = max(row["com_max_cm"], s["com_max_cm"])
    print("Setting: %s. Each cell: %s." % (setting, " / ".join(methods)))
    print()
    print("| category | clips | frames | joint angle (deg) | position (cm) | COM mean (cm) | "
          "COM max (cm) | foot skating (cm/s) |")
    print("|---|---|---|---|---|---|---|---|")
    for category in sorted({k[0] for k in table}, key=lambda c: (c == "(all)", c)):
        rows = [table[(category, m)] for m in methods]

        def cell(metric, mean=True):
            return " / ".join("%.1f" % (r[metric] / r["frames"] if mean else r[metric])
                              for r in rows)
        print("| %s | %d | %d | %s | %s | %s | %s | %s |" % (
            category, rows[0]["clips"], rows[0]["frames"], cell("joint_angle_deg"),
            cell("position_cm"), cell("com_mean_cm"), cell("com_max_cm", mean=False),
            cell("foot_skating_cm_s")))


if __name__ == "__main__":
    main()
