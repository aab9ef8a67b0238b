"""A baked scene saved and reopened keeps everything the bake wrote, and the
add-on goes on working in it.

After the reopen: the armature has the baked action (animating it through
its own slot in Blender 4.4+) with every bone's keys and the two contact
F-curves, each key as saved; the COM empty keeps its keyed path and its link
to the armature; the panel's figures are there. Then Extract COM and a second
bake work on the reopened file, the second bake keeping the first."""

import os
import shutil
import sys
import tempfile

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402

sys.path.insert(0, os.path.join(support.REPO, "scripts"))
import demo_scene  # noqa: E402


def keys(obj):
    """{(data_path, index): (frames, values)} of the F-curves animating obj."""
    out = {}
    for fc in support.fcurves(obj):
        co = np.empty(2 * len(fc.keyframe_points))
        fc.keyframe_points.foreach_get("co", co)
        out[(fc.data_path, fc.array_index)] = co
    return out


def main():
    args = support.parse_args(lambda p: p.add_argument("--keep", default=""))
    support.enable_addon(args)
    support.require_native(args)
    support.require_model(args)
    from poise import action_io, bake
    context = bpy.context
    armature, empty = demo_scene.build(context, fps=30, duration=3.0, model_path=args.model)
    context.view_layer.objects.active = empty
    support.check(bpy.ops.poise.bake(model_path=args.model) == {'FINISHED'}, "the bake failed")
    names = (armature.name, empty.name, armature.animation_data.action.name)
    baked, path = keys(armature), keys(empty)
    support.check(len(baked) == 3 + 4 * 15 + 2 and len(path) == 3,
                  "before saving: %d armature and %d empty channels" % (len(baked), len(path)))
    figures = (armature.poise.bake_frames, armature.poise.com_error_max_cm)

    with tempfile.TemporaryDirectory() as tmp:
        blend = os.path.join(tmp, "baked.blend")
        support.check(bpy.ops.wm.save_as_mainfile(filepath=blend) == {'FINISHED'},
                      "saving failed")
        if args.keep:
            shutil.copy(blend, args.keep)
        support.check(bpy.ops.wm.open_mainfile(filepath=blend) == {'FINISHED'},
                      "reopening failed")
        armature, empty = bpy.data.objects[names[0]], bpy.data.objects[names[1]]
        anim = armature.animation_data
        support.check(anim is not None and anim.action is not None
                      and anim.action.name == names[2],
                      "the reopened armature's action is %r, expected %r"
                      % (anim.action.name if anim and anim.action else None, names[2]))
        if action_io.SLOTTED:
            support.check(anim.action_slot is not None, "the reopened action has no slot")
        reopened = keys(armature)
        support.check(reopened.keys() == baked.keys(),
                      "channels differ after the reopen: %s"
                      % sorted(set(baked) ^ set(reopened)))
        for channel, co in baked.items():
            support.check(np.array_equal(reopened[channel], co),
                          "%s[%d] changed on save and reopen" % channel)
        for prop in bake.CONTACT_PROPERTIES:
            support.check(('["%s"]' % prop, 0) in reopened and prop in armature.keys(),
                          "the contact F-curve %s is gone" % prop)
        support.check(all(np.array_equal(keys(empty)[c], co) for c, co in path.items()),
                      "the COM empty's path changed")
        support.check(armature.poise.com_empty == empty and empty.poise.armature == armature,
                      "the rig and its COM empty lost their link")
        support.check((armature.poise.bake_frames, armature.poise.com_error_max_cm) == figures,
                      "the panel's figures changed")

        context.view_layer.objects.active = armature
        support.check(bpy.ops.poise.extract_com() == {'FINISHED'},
                      "Extract COM failed in the reopened file")
        support.check(len(keys(empty)[("location", 0)]) // 2 == figures[0],
                      "Extract COM keyed %d frames, expected %d"
                      % (len(keys(empty)[("location", 0)]) // 2, figures[0]))
        context.view_layer.objects.active = empty
        support.check(bpy.ops.poise.bake(model_path=args.model) == {'FINISHED'},
                      "a second bake failed in the reopened file")
        support.check(armature.animation_data.action.name != names[2]
                      and bpy.data.actions[names[2]].use_fake_user,
                      "the second bake did not keep the first")
        bpy.ops.wm.read_factory_settings(use_empty=True)
    print("OK: saved and reopened a bake (%d channels, %s); Extract COM and a re-bake work "
          "in it" % (len(baked), action_io.api_name()))


main()
