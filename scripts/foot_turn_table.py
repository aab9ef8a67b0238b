"""How fast the feet turn (gait_metrics.h foot_turn_max_deg), from `poise eval`
JSON files: per envelope group (each cell's worst window) and per held-out
category (from standing, generated and captured), the median over the cells
or clips, the worst, and how many cells go over 20 degrees in a frame. The
rows of docs/results.md, "How fast the feet turn":

    /usr/bin/python3 scripts/foot_turn_table.py \\
        --envelope docs/envelope/after.json --clips docs/gait/heldout_retrained.json
"""

import argparse
import collections
import json
import statistics

RUN_FROM = 2.2  # m/s, envelope.h kEnvelopeRunFrom
BAR = 20.0  # degrees in a frame, the figure counted


def envelope_rows(path):
    with open(path, encoding="utf-8") as f:
        cells = json.load(f)
    groups = collections.defaultdict(list)
    for cell in cells:
        kind = "runs" if cell["speed_m_s"] >= RUN_FROM else "walks"
        turn = max(w["foot_turn_max_deg"] for w in cell["windows"])
        groups["%s %s, %g s" % (cell["shape"], kind, cell["hold_s"])].append(turn)
        groups["all cells"].append(turn)
    for name in sorted(groups):
        turns = groups[name]
        print("| envelope, %s (%d) | %.1f | %.1f | %d |"
              % (name, len(turns), statistics.median(turns), max(turns),
                 sum(t > BAR for t in turns)))


def clip_rows(path):
    with open(path, encoding="utf-8") as f:
        clips = [c for c in json.load(f) if c["setting"] == "standing-keyed"]
    groups = collections.defaultdict(list)
    for clip in clips:
        pair = (clip["gait"]["foot_turn_max_deg"], clip["gait_truth"]["foot_turn_max_deg"])
        groups[clip["category"]].append(pair)
        groups["all clips"].append(pair)
    for name in sorted(groups):
        generated, captured = zip(*groups[name])
        print("| held-out %s (%d), generated / captured | %.1f / %.1f | %.1f / %.1f | %d / %d |"
              % (name, len(generated), statistics.median(generated), statistics.median(captured),
                 max(generated), max(captured), sum(t > BAR for t in generated),
                 sum(t > BAR for t in captured)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--envelope", help="poise eval --envelope --json output")
    parser.add_argument("--clips", help="poise eval CLIPS --json output (standing-keyed rows)")
    args = parser.parse_args()
    print("| what (from standing) | feet turn, most in a frame: median | worst | over %g deg |"
          % BAR)
    print("|---|---|---|---|")
    if args.envelope:
        envelope_rows(args.envelope)
    if args.clips:
        clip_rows(args.clips)


main()
