"""Baking onto armatures the animator already has (issue 20): a Mixamo-named
skeleton in A-pose, an Unreal-named one with its rolls, a root bone and facing
+Y, and one with a 4-bone spine, no clavicles, Euler rotation modes and a
locked channel, all built here (target_rigs.py), each baked from the demo
scene's COM path (walk, stop, crouching walk).

Per target, from what Blender evaluates (target_measures.py):
- the mapped joints, at the rig's size, are within --joints-cm (mean) of the
  Poise rig's;
- no rotation flips: each mapped bone turns from half frame to half frame
  within --turn-deg of how its rig joint turns;
- its feet skate at most --skate-margin-cm-s more than the Poise rig's;
- its COM is within --com-cm (every frame) of the COM path scaled as its
  root was, and the scale is the ratio of leg lengths;
- its rest pose is bit-identical before and after, its rotation modes are
  unchanged, a locked channel is not keyed, every keyed channel has a key at
  every frame, the root motion went where the target is set up for it.
"""

import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402
import target_rigs  # noqa: E402

sys.path.insert(0, os.path.join(support.REPO, "scripts"))
import demo_scene  # noqa: E402


def extra_args(parser):
    # The figures.
    parser.add_argument("--joints-cm", type=float, default=2.0)
    parser.add_argument("--skate-margin-cm-s", type=float, default=2.0)
    parser.add_argument("--com-cm", type=float, default=3.0)
    # A flip (a quaternion's sign or an Euler angle wrapping, a bone turning
    # the long way round) turns a bone tens of degrees more than its rig joint
    # in one frame. Turns otherwise equal the rig joint's (to 0.1 degree), but
    # where the feet are re-planted: the legs' IK turns them a few degrees
    # differently (measured: up to 3.7).
    parser.add_argument("--turn-deg", type=float, default=10.0)
    parser.add_argument("--only", default="", help="run this target only (by builder name)")
    parser.add_argument("--no-replant", action="store_true",
                        help="bake without re-planting the feet (to see the test fail)")


def measure(args, rig, empty, target, result, frames):
    """Prints and checks the measures of one target bake; returns them."""
    import target_measures as tm
    info = result["target"]
    joints, tails = info["joints"], info["tails"]
    # Every half frame: the flips show between keys. The other measures are
    # taken at the frames.
    halves = np.arange(frames[0], frames[-1] + 0.25, 0.5)
    heads, ends, half_rotations = tm.joint_tracks(target, halves, joints, tails)
    rig_heads, rig_tails, rig_half_rotations = tm.rig_tracks(rig, halves)
    heads, ends, rig_heads, rig_tails = heads[::2], ends[::2], rig_heads[::2], rig_tails[::2]
    rotations = half_rotations[::2]
    rig_inverse = np.linalg.inv(np.array(rig.matrix_world))

    def rig_space(p):
        return p @ rig_inverse[:3, :3].T + rig_inverse[:3, 3]

    back = tm.to_rig_size(heads, rig, info)
    joint_error = np.linalg.norm(back - rig_space(rig_heads), axis=2) * 100
    worst = np.unravel_index(joint_error.argmax(), joint_error.shape)

    turn = np.abs(tm.turn_degrees(half_rotations) - tm.turn_degrees(rig_half_rotations))
    turn_worst = np.unravel_index(turn.argmax(), turn.shape)

    fps = bpy.context.scene.render.fps
    feet = [rig_math_index(j) for j in ("LeftFoot", "RightFoot")]
    target_skate = tm.skating_cm_s(tm.to_rig_size(heads[:, feet], rig, info),
                                   tm.to_rig_size(ends[:, feet], rig, info), fps)
    rig_skate = tm.skating_cm_s(rig_space(rig_heads[:, feet]), rig_space(rig_tails[:, feet]),
                                fps)

    path = tm.from_rig_size(rig_space(result["target_path"]), rig, info)
    com_error = np.linalg.norm(tm.com(heads, ends) - path, axis=1) * 100

    expected_scale = tm.leg_length(target, joints) / tm.leg_length(
        rig, {j: j for j in joints})
    figures = {
        "joints_mean_cm": float(joint_error.mean()), "joints_max_cm": float(joint_error.max()),
        "worst_joint": "%s frame %d" % (list(joints)[worst[1]], frames[worst[0]]),
        "turn_diff_max_deg": float(turn.max()),
        "turn_worst": "%s frame %.1f" % (list(joints)[turn_worst[1]], halves[turn_worst[0]]),
        "turn_max_deg": float(tm.turn_degrees(rotations).max()),
        "skating_cm_s": target_skate, "rig_skating_cm_s": rig_skate,
        "com_mean_cm": float(com_error.mean()), "com_max_cm": float(com_error.max()),
        "scale": info["scale"], "expected_scale": expected_scale,
        "root_motion": info["root_motion"], "keyed": info["keyed"],
        "replanted_frames": info["corrected_frames"],
        "replant_max_cm": info["max_correction_m"] * 100,
    }
    print("%s (%s): joints %.2f cm mean, %.2f max (%s); turns within %.2f deg of the rig's "
          "(%s; largest turn %.1f deg/frame); skating %.2f cm/s (rig %.2f); COM %.2f cm mean, "
          "%.2f max; scale %.4f; root motion %s; %d bones keyed; feet re-planted on %d frames, "
          "up to %.1f cm" % (target.name, info["map_source"], figures["joints_mean_cm"],
                             figures["joints_max_cm"], figures["worst_joint"],
                             figures["turn_diff_max_deg"], figures["turn_worst"],
                             figures["turn_max_deg"], target_skate, rig_skate,
                             figures["com_mean_cm"], figures["com_max_cm"], info["scale"],
                             info["root_motion"], info["keyed"], info["corrected_frames"],
                             figures["replant_max_cm"]))
    support.check(abs(info["scale"] - expected_scale) < 1e-6,
                  "%s: scale %.6f, the leg lengths say %.6f" % (target.name, info["scale"],
                                                                expected_scale))
    support.check(figures["joints_mean_cm"] <= args.joints_cm,
                  "%s: mapped joints %.2f cm from the rig's on average (bound %.1f)"
                  % (target.name, figures["joints_mean_cm"], args.joints_cm))
    support.check(figures["turn_diff_max_deg"] <= args.turn_deg,
                  "%s: a bone turns %.1f deg more or less than its rig joint in one frame (%s): "
                  "a flip" % (target.name, figures["turn_diff_max_deg"], figures["turn_worst"]))
    support.check(target_skate <= rig_skate + args.skate_margin_cm_s,
                  "%s: feet skate %.2f cm/s, the rig's %.2f"
                  % (target.name, target_skate, rig_skate))
    support.check(figures["com_max_cm"] <= args.com_cm,
                  "%s: COM %.2f cm from the scaled path (bound %.1f)"
                  % (target.name, figures["com_max_cm"], args.com_cm))
    return figures


def rig_math_index(joint):
    from poise import rig_math
    return rig_math.JOINTS.index(joint)


def check_keys(target, action, frames, modes_before):
    """Every keyed curve has a key at every frame; rotation modes unchanged;
    Euler bones keyed on rotation_euler, quaternion bones on
    rotation_quaternion; locked channels not keyed."""
    curves = support.fcurves(target)
    support.check(target.animation_data.action == action, "the target's action is not the bake")
    for fc in curves:
        co = np.empty(2 * len(fc.keyframe_points))
        fc.keyframe_points.foreach_get("co", co)
        if fc.data_path.endswith('"]') and '["' in fc.data_path.split(".")[-1]:
            continue  # a constant switch property
        support.check(np.array_equal(co[0::2], frames),
                      "%s[%d]: keys at %s..., expected one at every frame"
                      % (fc.data_path, fc.array_index, co[0:6:2]))
    by_bone = {}
    for fc in curves:
        if fc.data_path.startswith('pose.bones["'):
            name = fc.data_path.split('"')[1]
            by_bone.setdefault(name, set()).add((fc.data_path.split(".")[-1], fc.array_index))
    for pb in target.pose.bones:
        support.check(pb.rotation_mode == modes_before[pb.name],
                      "bone %s: rotation mode changed from %s to %s"
                      % (pb.name, modes_before[pb.name], pb.rotation_mode))
        channels = by_bone.get(pb.name, set())
        if not channels:
            continue
        wanted = {'QUATERNION': "rotation_quaternion",
                  'AXIS_ANGLE': "rotation_axis_angle"}.get(pb.rotation_mode, "rotation_euler")
        rotation = {c for c in channels if c[0].startswith("rotation")}
        support.check(rotation and all(c[0] == wanted for c in rotation),
                      "bone %s (%s) keyed on %s" % (pb.name, pb.rotation_mode, sorted(rotation)))
        for axis in range(3):
            if pb.lock_rotation[axis] and pb.rotation_mode not in ('QUATERNION', 'AXIS_ANGLE'):
                support.check((wanted, axis) not in channels,
                              "bone %s: locked rotation axis %d is keyed" % (pb.name, axis))


def bake_target(args, rig, empty, builder):
    from poise import target_bake
    context = bpy.context
    target = builder(context, rig)
    rest_before = __import__("target_measures").rest_snapshot(target)
    modes_before = {pb.name: pb.rotation_mode for pb in target.pose.bones}
    object_before = [tuple(row) for row in target.matrix_world]
    target.poise_target.replant_feet = not args.no_replant
    context.view_layer.objects.active = empty
    result = target_bake.bake(context, target=target.name, model_path=args.model)
    info = result["target"]
    frames = np.arange(context.scene.frame_start, context.scene.frame_end + 1, dtype=float)
    import target_measures as tm
    support.check(tm.rest_snapshot(target) == rest_before,
                  "%s: the rest pose changed" % target.name)
    check_keys(target, info["action"], frames, modes_before)
    from poise import action_io
    result["target_path"] = action_io.sample_world_location(context.scene, empty, frames)
    figures = measure(args, rig, empty, target, result, frames)
    # Root motion: where the target is set up for it.
    curves = {(fc.data_path, fc.array_index) for fc in support.fcurves(target)}
    if builder is target_rigs.unreal_with_rolls:
        support.check(info["root_motion"] == 'ROOT_BONE' and
                      ('pose.bones["root"].location', 1) in curves,
                      "the Unreal target's root motion is not on its root bone")
    if builder is target_rigs.four_bone_spine:
        support.check(info["root_motion"] == 'OBJECT' and ("location", 1) in curves,
                      "the keyed object's root motion is not on the object")
    if builder is target_rigs.mixamo_apose:
        support.check(info["root_motion"] == 'HIPS' and
                      [tuple(row) for row in target.matrix_world] == object_before,
                      "the Mixamo target's root motion is not on its hips")
    return figures


def main():
    args = support.parse_args(extra_args)
    support.enable_addon(args)
    support.require_native(args)
    support.require_model(args)
    context = bpy.context
    rig, empty = demo_scene.build(context, fps=30, model_path=args.model)
    builders = [target_rigs.mixamo_apose, target_rigs.unreal_with_rolls,
                target_rigs.four_bone_spine]
    if args.only:
        builders = [b for b in builders if b.__name__ == args.only]
    for builder in builders:
        bake_target(args, rig, empty, builder)
    print("OK: bakes onto %d test-built armatures" % len(builders))


main()
