"""Facing from the COM empty: a keyed turn of the empty about Z turns the
baked body; an unkeyed empty lets the body face its travel (and its facing
arrow is not drawn); Extract COM keys the facing back onto the empty, so
extract + re-bake keeps it.

The empty walks 6 s along -Y at 1 m/s (the rig's rest facing); its Z
rotation is keyed 0 until 2 s and 90 degrees from 3 s on (Bezier keys, as an
animator sets them): the Hips must turn by 90 +- 10 degrees. The heading is
read from Blender's evaluated pose bones, independently of the core.
"""

import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402


def hips_heading(armature, frame):
    """World heading of the Hips bone (radians, 0 facing -Y) at `frame`."""
    bpy.context.scene.frame_set(int(frame))
    bone = armature.pose.bones["Hips"]
    rest = bone.bone.matrix_local.to_3x3()
    # The rig's Hips world rotation: the pose matrix with the rest removed.
    rotation = (armature.matrix_world.to_3x3() @ bone.matrix.to_3x3() @ rest.inverted())
    forward = rotation @ __import__("mathutils").Vector((0.0, -1.0, 0.0))
    return math.atan2(forward.x, -forward.y)


def key_walk(empty, scene, turn_degrees):
    """Keys the empty 6 s along -Y at 1 m/s (after 1 s standing); when
    turn_degrees is not None, also its Z rotation."""
    start = np.array(empty.location)
    fps = scene.render.fps
    anim = empty.animation_data or empty.animation_data_create()
    anim.action = bpy.data.actions.new("FacingWalk")
    for k, t in enumerate(np.arange(0.0, 7.01, 0.25)):
        s = 0.0 if t < 1 else (t - 1.0) - 0.25 * (1 - min(1.0, (t - 1.0) / 0.5)) ** 2
        empty.location = (start[0], start[1] - max(0.0, s), start[2])
        empty.keyframe_insert("location", frame=1 + t * fps)
        if turn_degrees is not None:
            angle = 0.0 if t <= 2 else (turn_degrees if t >= 3 else turn_degrees * (t - 2))
            empty.rotation_euler = (0.0, 0.0, math.radians(angle))
            empty.keyframe_insert("rotation_euler", index=2, frame=1 + t * fps)
    scene.frame_end = 1 + 7 * fps


def build(args, turn_degrees):
    empty = support.new_rig_scene(args, 30)
    key_walk(empty, bpy.context.scene, turn_degrees)
    return empty.poise.armature, empty


def check_arrow_shows_only_keyed_facing(args):
    """The arrow is drawn only while the empty's rotation is keyed: unkeyed,
    the body faces its travel, which the arrow cannot show (issue 18)."""
    from poise import action_io
    scene = bpy.context.scene
    empty = support.new_rig_scene(args, 30)
    arrows = [c for c in empty.children if c.empty_display_type == 'SINGLE_ARROW']
    support.check(len(arrows) == 1, "the COM empty has no facing arrow")
    arrow = arrows[0]
    support.check(arrow.hide_viewport, "a new rig's arrow is drawn with no facing keyed")
    key_walk(empty, scene, None)
    bpy.context.view_layer.update()
    support.check(arrow.hide_viewport, "the arrow is drawn with only the location keyed")
    empty.rotation_euler = (0.0, 0.0, 0.5)
    empty.keyframe_insert("rotation_euler", index=2, frame=1)
    bpy.context.view_layer.update()
    support.check(not arrow.hide_viewport, "the arrow is hidden with the rotation keyed")
    bag = action_io.channelbag(empty.animation_data.action, empty)
    action_io.remove_fcurves(bag, {"rotation_euler"})
    bpy.context.view_layer.update()
    support.check(arrow.hide_viewport, "the arrow is still drawn after its keys were deleted")
    print("the facing arrow is drawn only while the rotation is keyed")


def main():
    args = support.parse_args()
    support.enable_addon(args)
    support.require_native(args)
    support.require_model(args)
    check_arrow_shows_only_keyed_facing(args)

    # The empty shows its facing: a child arrow along its -Y.
    armature, empty = build(args, 90.0)
    arrows = [c for c in empty.children if c.empty_display_type == 'SINGLE_ARROW']
    support.check(len(arrows) == 1, "the COM empty has no facing arrow")
    bpy.context.view_layer.update()
    support.check(not arrows[0].hide_viewport, "the arrow of a keyed facing is hidden")
    arrow_axis = arrows[0].matrix_world.to_3x3() @ __import__("mathutils").Vector((0, 0, 1))
    support.check(arrow_axis.y < -0.99, "the facing arrow does not point along -Y at rest: %s"
                  % (tuple(arrow_axis),))

    result = bpy.ops.poise.bake(model_path=args.model)
    support.check(result == {'FINISHED'}, "bake returned %r" % result)
    support.check(armature.poise.facing_keyed, "the keyed rotation was not used as the facing")
    before = np.mean([hips_heading(armature, f) for f in range(31, 46)])
    after = np.mean([hips_heading(armature, f) for f in range(150, 211)])
    turn = math.degrees(after - before)
    print("keyed 90-degree turn: the Hips turned %.1f degrees (%.1f -> %.1f)"
          % (turn, math.degrees(before), math.degrees(after)))
    support.check(abs(turn - 90.0) <= 10.0, "the Hips turned %.1f degrees, expected 90 +- 10"
                  % turn)

    # Extract COM keys the facing back; a re-bake from it keeps the turn.
    bpy.context.view_layer.objects.active = armature
    result = bpy.ops.poise.extract_com()
    support.check(result == {'FINISHED'}, "extract_com returned %r" % result)
    fcurves = [fc for fc in support.fcurves(empty)
               if fc.data_path == "rotation_euler" and fc.array_index == 2]
    support.check(len(fcurves) == 1, "Extract COM did not key the empty's facing")
    keyed = math.degrees(fcurves[0].evaluate(180) - fcurves[0].evaluate(40))
    support.check(abs(keyed - turn) <= 10.0, "the extracted facing turns %.1f degrees, the bake "
                  "%.1f" % (keyed, turn))
    bpy.context.view_layer.objects.active = empty
    bpy.ops.poise.bake(model_path=args.model)
    again = math.degrees(np.mean([hips_heading(armature, f) for f in range(150, 211)]) -
                         np.mean([hips_heading(armature, f) for f in range(31, 46)]))
    print("extract + re-bake: the Hips turn %.1f degrees" % again)
    support.check(abs(again - 90.0) <= 10.0, "after extract + re-bake the Hips turn %.1f "
                  "degrees, expected 90 +- 10" % again)

    # No rotation keys: the body faces its travel (-Y) and does not turn.
    armature, empty = build(args, None)
    bpy.ops.poise.bake(model_path=args.model)
    support.check(not armature.poise.facing_keyed, "an unkeyed rotation was taken as facing")
    headings = [math.degrees(hips_heading(armature, f)) for f in range(60, 211, 10)]
    print("unkeyed: Hips headings %s" % ["%.0f" % h for h in headings])
    support.check(max(abs(h) for h in headings) < 15.0,
                  "walking along -Y unkeyed, the body should face -Y (heading 0), got %s"
                  % headings)
    print("OK: facing from the COM empty")


main()
