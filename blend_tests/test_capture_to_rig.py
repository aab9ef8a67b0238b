"""From a capture to the model's body (issue 18, items 1, 3 and 4).

1. Import BVH reads a file whose End Sites are all 0 0 0 (a trimmed CMU
   fixture, native/tests/fixtures/mocap/69_01_1_zero_end_sites_30f.bvh): the
   Head and Hand bones get a length from the rig's proportions and the import
   says so.
4. Extract COM from a real capture (08_01_240f.bvh, a CMU walk whose COM is
   14 cm below the model body's doing the same motion) keys the COM of the model's body doing that
   motion, as `poise com --model-body` makes it: checked against the same
   conform written out here in numpy (root path scaled by the leg-length
   ratio about the first frame's ground point, then the 5th-percentile
   lowest foot put on z = 0); the report says what was scaled. Baked, the
   model's body walks at its own height; from the capture's own COM it
   crouches.
3. After Extract COM the model's rig is the active object, so Bake bakes it;
   Bake with the capture active refuses, naming the rig, and changes nothing.
"""

import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402

FIXTURES = os.path.join(support.REPO, "native", "tests", "fixtures", "mocap")


def import_fixture(name):
    path = os.path.join(FIXTURES, name)
    reports = []
    from poise import import_bvh
    armature = import_bvh.import_bvh(bpy.context, path,
                                     report=lambda level, message: reports.append(message))
    return armature, reports


def check_zero_end_sites():
    from poise import rig_math
    zero, reports = import_fixture("69_01_1_zero_end_sites_30f.bvh")
    full, _ = import_fixture("69_01_1_60f.bvh")
    for joint in ("Head", "LeftHand", "RightHand", "LeftFoot", "RightFoot"):
        made = zero.data.bones[joint].length
        captured = full.data.bones[joint].length
        support.check(0.5 * captured < made < 2.0 * captured,
                      "%s: %.1f cm long from zero End Sites, %.1f cm from the capture's own"
                      % (joint, 100 * made, 100 * captured))
    notes = [m for m in reports if "has no length" in m]
    support.check(len(notes) == 3, "the import names the tails it made: %s" % reports)
    support.check(len(zero.data.bones) == rig_math.JOINT_COUNT, "bones: %d"
                  % len(zero.data.bones))
    # The operator, as a user runs it, too.
    path = os.path.join(FIXTURES, "69_01_1_zero_end_sites_30f.bvh")
    support.check(bpy.ops.poise.import_bvh(filepath=path) == {'FINISHED'},
                  "Import BVH refused the zero End Sites")
    print("zero End Sites: Head %.1f cm, hands %.1f cm (the capture's own: %.1f, %.1f)"
          % (100 * zero.data.bones["Head"].length, 100 * zero.data.bones["LeftHand"].length,
             100 * full.data.bones["Head"].length, 100 * full.data.bones["LeftHand"].length))
    for armature in (zero, full, bpy.context.active_object):
        data = armature.data
        bpy.data.objects.remove(armature)
        bpy.data.armatures.remove(data)


def leg_length(offsets):
    from poise import rig_math
    j = rig_math.JOINTS.index
    return 0.5 * sum(np.linalg.norm(offsets[j(name)])
                     for name in ("LeftLeg", "LeftFoot", "RightLeg", "RightFoot"))


def conformed_com(module, rest, root, rotations, model):
    """The COM of the model's body doing the motion, conformed as
    clip_ops.h ConformToSkeleton documents it, written out here."""
    from poise import rig_math
    scale = leg_length(model.rest_offsets) / leg_length(rest.offsets)
    out = np.array(root, dtype=float)
    out[:, :2] = out[0, :2] + scale * (out[:, :2] - out[0, :2])
    out[:, 2] *= scale
    joints, tails = module.forward_kinematics(model.rest_offsets, model.end_offsets, out,
                                              rotations)
    feet = list(rig_math.FEET)
    lowest = np.minimum(joints[:, feet, 2], tails[:, feet, 2]).min(axis=1)
    out[:, 2] -= np.sort(lowest)[len(lowest) // 20]  # the 5th percentile, as FloorHeight
    return module.center_of_mass(model.rest_offsets, model.end_offsets, out, rotations), scale


def location_keys(empty, n):
    out = np.empty((n, 3))
    for fc in support.fcurves(empty):
        if fc.data_path == "location":
            co = np.empty(2 * len(fc.keyframe_points))
            fc.keyframe_points.foreach_get("co", co)
            out[:, fc.array_index] = co[1::2]
    return out


def bake_height(args, rig):
    """(median Hips height of the rig's bake, the model's standing Hips height)."""
    from poise import action_io, models, rig_armature
    support.check(rig.poise.has_bake, "the rig was not baked")
    standing_root, _ = models.load_model(args.model).standing_pose()
    location, basis = action_io.read_pose_track(rig, np.arange(1, 61, dtype=float))
    root, _ = rig_armature.RestFrame(rig).from_pose_bones(location, basis)
    return float(np.median(root[:, 2])), float(standing_root[2])


def check_extract_to_model_body(args, module):
    from poise import action_io, extract, models, rig_armature
    context = bpy.context
    context.scene.poise.model_path = args.model
    capture, _ = import_fixture("08_01_240f.bvh")
    context.view_layer.objects.active = capture
    capture_action = capture.animation_data.action
    reports = []
    extract.extract_com(context, model_path=args.model,
                        report=lambda level, message: reports.append(message))
    empty = capture.poise.com_empty
    rig = empty.poise.armature
    support.check(rig is not None and rig != capture, "no rig of the model's body was offered")
    # Item 3: the offered rig is what a Bake from the selection animates.
    support.check(context.view_layer.objects.active == rig and rig.select_get(),
                  "after Extract COM the active object is %r, not the model's rig %r"
                  % (context.view_layer.objects.active.name, rig.name))

    # Item 4: the keys are the model body's COM of the conformed motion.
    model = models.load_model(args.model)
    rest = rig_armature.RestFrame(capture)
    frames = np.arange(1, 61, dtype=float)
    location, basis = action_io.read_pose_track(capture, frames)
    root, rotations = rest.from_pose_bones(location, basis)
    expected, scale = conformed_com(module, rest, root, rotations, model)
    keys = location_keys(empty, len(frames))
    support.check(np.abs(keys - expected).max() < 1e-4,
                  "the extracted COM is %.1f mm from the model body's conformed COM"
                  % (1000 * np.abs(keys - expected).max()))
    own = module.center_of_mass(rest.offsets, rest.end_offsets, root, rotations)
    support.check(abs(scale - 1) > 0.015, "the fixture's body is the model's (scale %.3f): "
                  "the test cannot tell a conformed path" % scale)
    said = [m for m in reports if "scaled by %.3f" % scale in m]
    support.check(said, "the report does not say what was scaled: %s" % reports)
    print("extract: %s" % said[0])
    print("COM height: capture %.3f m, conformed %.3f m"
          % (np.median(own[:, 2]), np.median(keys[:, 2])))

    # Item 3: Bake with the capture active refuses, naming the rig.
    context.view_layer.objects.active = capture
    snapshot = support.scene_snapshot(context.scene)
    message = support.expect_operator_error(lambda: bpy.ops.poise.bake(model_path=args.model),
                                            rig.name)
    support.check(capture.name in message and "Select" in message, "message: %s" % message)
    support.check(support.scene_snapshot(context.scene) == snapshot and
                  capture.animation_data.action == capture_action,
                  "the refused bake changed the scene")

    # Baked from the conformed path the model's body walks at its height;
    # from the capture's own it crouches.
    context.view_layer.objects.active = rig
    support.check(bpy.ops.poise.bake(model_path=args.model) == {'FINISHED'}, "bake failed")
    height, standing = bake_height(args, rig)
    context.view_layer.objects.active = capture
    extract.extract_com(context, model_path=args.model, conform=False)
    context.view_layer.objects.active = rig
    support.check(bpy.ops.poise.bake(model_path=args.model) == {'FINISHED'}, "bake failed")
    crouched, _ = bake_height(args, rig)
    print("Hips median: %.3f m from the conformed COM, %.3f m from the capture's own; the "
          "model stands at %.3f m" % (height, crouched, standing))
    support.check(standing - height < 0.04, "from the conformed path the body crouches by "
                  "%.1f cm" % (100 * (standing - height)))
    support.check(standing - crouched > standing - height + 0.03,
                  "the conformed path does not change how the body stands (%.3f against %.3f)"
                  % (height, crouched))


def main():
    args = support.parse_args()
    support.enable_addon(args)
    module = support.require_native(args)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 30, 1.0
    scene.frame_start = 1
    check_zero_end_sites()
    support.require_model(args)
    check_extract_to_model_body(args, module)
    print("OK: zero End Sites imported; Extract COM conforms the path to the model's body "
          "and Bake animates that body, never the capture")


main()
