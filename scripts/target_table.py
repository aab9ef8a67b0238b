"""The per-target measures (docs/target/*.json, written by the target blend
tests' --figures) as one Markdown table, a row per target and Blender:

    /usr/bin/python3 scripts/target_table.py docs/target/bake_3.4.json ... > table.md
"""

import json
import sys


def main(paths):
    print("| target | Blender | joints cm (asserted) | as placed cm | limbs cm, arms / legs "
          "| turned as the rig, deg: torso and arms max / legs mean "
          "| skating cm/s, target vs rig | COM mean / max cm "
          "| COM about its standing offset, mean / max cm | turns within deg "
          "| feet re-planted (max cm) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for path in paths:
        with open(path, encoding="utf-8") as f:
            for row in json.load(f):
                print("| %s | %s | %.2f%s | %.2f | %.2f / %.2f | %.2f / %.2f | %.2f vs %.2f "
                      "| %.2f / %.2f | %.2f / %.2f | %.2f | %d (%.1f) |"
                      % (row["target"], row["blender"], row["joints_mean_cm"],
                         " (about the centroid)" if row["centred"] else "",
                         row["joints_raw_mean_cm"], row["arms_mean_cm"], row["legs_mean_cm"],
                         row["turned_as_rig_max_deg"], row["turned_as_rig_legs_deg"],
                         row["skating_cm_s"],
                         row["rig_skating_cm_s"], row["com_mean_cm"], row["com_max_cm"],
                         row["com_moving_mean_cm"], row["com_moving_max_cm"],
                         row["turn_diff_max_deg"], row["replanted_frames"],
                         row["replant_max_cm"]))


main(sys.argv[1:])
