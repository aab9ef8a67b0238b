"""The scripted 6 s scene: add the rig, key the COM empty, bake, check the result.

Checks: a new action with a key at every frame for the root and all 15 bones
(the previous action kept); the armature's COM, computed here from pose-bone
world positions with the rig masses, equals the core's COM of the baked
action (1e-5 m) and follows the empty (--com-mean-cm / --com-max-cm); the
feet stay near the floor; nothing else in the scene changed. Run at 30 fps
and at 24 fps (resampled to 30 and back).
"""

import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402

sys.path.insert(0, os.path.join(support.REPO, "scripts"))
import demo_scene  # noqa: E402


def extra_args(parser):
    # Bounds reached by the shipped model (docs/results.md): the COM follows
    # the empty exactly while walking and standing; in the 25 cm crouch the
    # model lowers the body only part of the way and the feet may not go
    # through the floor, so the COM stays up to ~10 cm above the empty there.
    parser.add_argument("--com-mean-cm", type=float, default=3.0)
    parser.add_argument("--com-max-cm", type=float, default=15.0)
    parser.add_argument("--foot-high-cm", type=float, default=12.0,
                        help="largest height of the lowest foot point in any frame")
    parser.add_argument("--foot-low-cm", type=float, default=-3.0,
                        help="lowest a foot may go below the floor")


def pose_bone_com(armature, frames):
    """COM (world) from Blender's evaluated pose bones at each frame, and the
    lowest foot point per frame."""
    from poise import rig_math
    scene = bpy.context.scene
    masses = np.array(rig_math.MASSES)
    com, low = [], []
    matrix = np.array(armature.matrix_world)
    for frame in frames:
        scene.frame_set(int(frame))
        heads = np.array([tuple(armature.pose.bones[j].head) for j in rig_math.JOINTS])
        tails = np.array([tuple(armature.pose.bones[j].tail) for j in rig_math.JOINTS])
        heads = heads @ matrix[:3, :3].T + matrix[:3, 3]
        tails = tails @ matrix[:3, :3].T + matrix[:3, 3]
        com.append((masses[:, None] * 0.5 * (heads + tails)).sum(0) / masses.sum())
        feet = list(rig_math.FEET)
        low.append(min(heads[feet, 2].min(), tails[feet, 2].min()))
    return np.array(com), np.array(low)


def check_keys(action, frames):
    from poise import rig_math
    paths = [('pose.bones["Hips"].location', i) for i in range(3)]
    paths += [('pose.bones["%s"].rotation_quaternion' % j, i)
              for j in rig_math.JOINTS for i in range(4)]
    curves = {(fc.data_path, fc.array_index): fc for fc in action.fcurves}
    for key in paths:
        fc = curves.get(key)
        support.check(fc is not None, "action %s has no F-curve %s[%d]" % (action.name, *key))
        co = np.empty(2 * len(fc.keyframe_points))
        fc.keyframe_points.foreach_get("co", co)
        support.check(np.array_equal(co[0::2], frames),
                      "%s[%d]: keys at %s..., expected one at every frame %d-%d"
                      % (key[0], key[1], co[0:6:2], frames[0], frames[-1]))


def bake_scene(args, fps):
    from poise import action_io, core
    context = bpy.context
    scene = context.scene
    armature, empty = demo_scene.build(context, fps=fps, model_path=args.model)
    # A previous action the bake must keep.
    old = bpy.data.actions.new("PreviousAction")
    armature.animation_data_create().action = old

    context.view_layer.objects.active = empty
    untouched = {name: value for name, value in support.scene_snapshot(scene)["objects"].items()
                 if name != armature.name}
    actions_before = set(a.name for a in bpy.data.actions)
    frame_before = scene.frame_current
    result = bpy.ops.poise.bake(model_path=args.model)
    support.check(result == {'FINISHED'}, "bake returned %r" % result)

    action = armature.animation_data.action
    support.check(action is not None and action != old, "the bake did not assign a new action")
    support.check(old.name in bpy.data.actions and old.use_fake_user,
                  "the previous action was not kept")
    support.check(set(a.name for a in bpy.data.actions) - actions_before == {action.name},
                  "the bake must add exactly one action")
    snapshot = support.scene_snapshot(scene)
    support.check({n: v for n, v in snapshot["objects"].items() if n != armature.name}
                  == untouched, "the bake changed other objects")
    support.check(snapshot["frame"] == frame_before, "the bake changed the current frame")

    frames = np.arange(scene.frame_start, scene.frame_end + 1, dtype=float)
    check_keys(action, frames)

    com_blender, low = pose_bone_com(armature, frames)
    com_core = core.armature_com_track(armature, frames)
    conversion = np.abs(com_blender - com_core).max()
    support.check(conversion < 1e-5, "pose-bone COM differs from the core's by %.2e m"
                  % conversion)
    target = action_io.sample_world_location(scene, empty, frames)
    error = np.linalg.norm(com_blender - target, axis=1) * 100
    stats = armature.poise
    print("fps %d: %d frames baked in %.2f s; COM error mean %.2f cm, max %.2f cm "
          "(panel: %.2f / %.2f); lowest foot point %.1f..%.1f cm; foot skating %.1f cm/s; "
          "conversion %.1e m" % (fps, len(frames), stats.bake_seconds, error.mean(),
                                 error.max(), stats.com_error_mean_cm, stats.com_error_max_cm,
                                 low.min() * 100, low.max() * 100, stats.foot_skate_cm_s,
                                 conversion))
    support.check(abs(error.mean() - stats.com_error_mean_cm) < 0.05,
                  "the panel's COM error disagrees with the measured one")
    support.check(error.mean() < args.com_mean_cm and error.max() < args.com_max_cm,
                  "COM does not follow the empty: mean %.2f cm (bound %.1f), max %.2f cm "
                  "(bound %.1f)" % (error.mean(), args.com_mean_cm, error.max(),
                                    args.com_max_cm))
    support.check(low.min() * 100 > args.foot_low_cm,
                  "a foot goes %.1f cm below the floor" % (-low.min() * 100))
    support.check(low.max() * 100 < args.foot_high_cm,
                  "both feet are off the floor by %.1f cm at some frame" % (low.max() * 100))

    # A second bake adds another action and keeps the first bake's.
    bpy.ops.poise.bake(model_path=args.model)
    support.check(armature.animation_data.action != action and action.name in bpy.data.actions,
                  "a second bake must keep the first bake's action")


def main():
    args = support.parse_args(extra_args)
    support.enable_addon(args)
    support.require_native(args)
    support.require_model(args)
    bake_scene(args, 30)
    bake_scene(args, 24)
    print("OK: scripted scene bake")


main()
