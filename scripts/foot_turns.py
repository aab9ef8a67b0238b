"""Where the feet turn fastest in a bake: bakes a path of the suite
(native/paths/suite.json), or the demo scene with --path demo, onto the Poise
rig in Blender and prints, for each foot, the most it turns in a frame, its
pitch range (ankle to toe, degrees above the horizontal) and how many frames
it points more than 60 degrees down, then the frames where its world rotation
turns most from one frame to the next, with the foot's pitch and heading on
both frames, the ankle's height and both contact F-curves. For finding the
frames behind the gait measures' foot_turn_max_deg (docs/results.md, "A
swinging foot no longer snaps onto its toes", "How fast the feet turn").

    blender -b --factory-startup --python scripts/foot_turns.py -- \\
        --model models/poise_default.pmdl --addon-dir addon --path walk_1.6 [--worst 4]
"""

import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "blend_tests"))
import poise_test_support as support  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def pitch_and_heading(direction):
    """Degrees: the direction's angle above the horizontal, and its heading
    from +X about +Z."""
    pitch = np.degrees(np.arctan2(direction[2], np.linalg.norm(direction[:2])))
    return pitch, np.degrees(np.arctan2(direction[1], direction[0]))


def main():
    def extra(parser):
        parser.add_argument("--path", default="walk_1.6",
                            help="a path of the suite, by name, or 'demo' (the demo scene)")
        parser.add_argument("--worst", type=int, default=4, help="frames to print per foot")
    args = support.parse_args(extra)
    support.enable_addon(args)
    import demo_scene  # these import poise: after the add-on is enabled
    import target_measures
    from poise import rig_math
    context = bpy.context
    if args.path == "demo":
        rig, empty = demo_scene.build(context, fps=30, model_path=args.model)
    else:
        rig, empty = demo_scene.build_suite_path(context, args.path, fps=30,
                                                 model_path=args.model)
    context.view_layer.objects.active = empty
    bpy.ops.poise.bake(model_path=args.model)
    scene = context.scene
    frames = np.arange(scene.frame_start, scene.frame_end + 1, dtype=float)
    heads, tails, rotations = target_measures.rig_tracks(rig, frames)
    turn = target_measures.turn_degrees(rotations)
    curves = {fc.data_path: fc for fc in support.fcurves(rig)}
    contacts = [curves.get('["poise_contact_left"]'), curves.get('["poise_contact_right"]')]

    def contact_at(frame):
        return "".join("-" if fc is None else ("L", "R")[i] if fc.evaluate(frame) > 0.5 else "."
                       for i, fc in enumerate(contacts))

    print("%s: %d frames; contacts shown as L/R planted, . in the air" % (args.path, len(frames)))
    for side in ("LeftFoot", "RightFoot"):
        k = rig_math.JOINTS.index(side)
        pitch = np.array([pitch_and_heading(d)[0] for d in tails[:, k] - heads[:, k]])
        print("%s: turns at most %.1f deg in a frame; pitch %.1f to %.1f deg; %d frames more "
              "than 60 deg down" % (side, turn[:, k].max(), pitch.min(), pitch.max(),
                                    (pitch < -60).sum()))
        for w in sorted(np.argsort(turn[:, k])[-args.worst:]):
            before = pitch_and_heading(tails[w, k] - heads[w, k])
            after = pitch_and_heading(tails[w + 1, k] - heads[w + 1, k])
            print("%s frame %d -> %d: turns %.1f deg; pitch %.1f -> %.1f, heading %.1f -> %.1f; "
                  "ankle %.3f -> %.3f m; contacts %s -> %s"
                  % (side, frames[w], frames[w + 1], turn[w, k], before[0], after[0], before[1],
                     after[1], heads[w, k, 2], heads[w + 1, k, 2], contact_at(frames[w]),
                     contact_at(frames[w + 1])))


main()
