"""A scene baked and saved in Blender 3.4 (legacy actions: Action.fcurves,
no slots) opens in this Blender and the add-on works on it: Blender 4.4+
converts its actions to slotted ones on loading, and the add-on reads the
bake through the armature's slot (every bone's keys and the contact
F-curves, each key as 3.4 wrote it), Extracts COM from it and bakes again.

    ... test_open_older_file.py -- --blend build/blend_tests/baked_3.4.blend

The file is written by blend_save_reopen (Blender 3.4, --keep)."""

import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402


def main():
    args = support.parse_args(lambda p: p.add_argument("--blend", required=True))
    support.enable_addon(args)
    support.require_native(args)
    support.require_model(args)
    from poise import action_io, bake
    support.check(os.path.exists(args.blend), "%s is missing: blend_save_reopen (Blender 3.4) "
                  "writes it" % args.blend)
    support.check(bpy.ops.wm.open_mainfile(filepath=args.blend) == {'FINISHED'},
                  "cannot open %s" % args.blend)
    armature = next(o for o in bpy.data.objects if o.type == 'ARMATURE' and o.poise.com_empty)
    empty = armature.poise.com_empty
    curves = action_io.fcurves(armature)
    support.check(len(curves) == 3 + 4 * 15 + 2,
                  "the 3.4 bake animates %d channels of the armature here, expected 65"
                  % len(curves))
    paths = {fc.data_path for fc in curves}
    for prop in bake.CONTACT_PROPERTIES:
        support.check('["%s"]' % prop in paths, "the contact F-curve %s is not read" % prop)
    frames = armature.poise.bake_frames
    for fc in curves:
        support.check(len(fc.keyframe_points) == frames, "%s[%d]: %d keys, expected %d"
                      % (fc.data_path, fc.array_index, len(fc.keyframe_points), frames))
    if action_io.SLOTTED:
        slot = armature.animation_data.action_slot
        support.check(slot is not None, "the converted action has no slot for the armature")
    bpy.context.view_layer.objects.active = armature
    support.check(bpy.ops.poise.extract_com() == {'FINISHED'}, "Extract COM failed")
    location = [fc for fc in action_io.fcurves(empty) if fc.data_path == "location"]
    support.check(len(location) == 3 and all(len(fc.keyframe_points) == frames
                                             for fc in location),
                  "Extract COM keyed %s" % [len(fc.keyframe_points) for fc in location])
    co = np.empty(2 * frames)
    location[0].keyframe_points.foreach_get("co", co)
    support.check(np.all(np.isfinite(co)), "non-finite COM keys")
    bpy.context.view_layer.objects.active = empty
    old = armature.animation_data.action.name
    support.check(bpy.ops.poise.bake(model_path=args.model) == {'FINISHED'}, "re-bake failed")
    support.check(armature.animation_data.action.name != old
                  and len(action_io.fcurves(armature)) == 65,
                  "the re-bake wrote no new action for the armature")
    print("OK: a bake saved in Blender 3.4 read, extracted and re-baked in Blender %s (%s)"
          % (bpy.app.version_string, action_io.api_name()))


main()
