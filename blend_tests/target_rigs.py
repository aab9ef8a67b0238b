"""Armatures the target tests build from bone heads, tails and rolls written
here (issue 20): a Mixamo-named skeleton in A-pose, an Unreal-mannequin-named
one with its rolls and a root bone, facing +Y, and one with a 4-bone spine and
no clavicles, in Euler rotation modes with a locked channel; and
generate_rigify(), Rigify's human rig (Blender's bundled add-on), generated.

Each is laid out on the Poise rig's own rest (the model's body, a T-pose
facing -Y) scaled by a factor, with the bones real rigs add in between
(several spine bones, a neck, clavicles, twist bones, toes), so that a correct
transfer puts its joints where the scaled rig's are; only the lower-spine and
neck bones, which share a bend, move the joints above them a little.
"""

import math

import bpy
import numpy as np
from mathutils import Matrix, Vector

from poise_test_support import check


def rig_rest(rig):
    """{joint: (head, tail)} of the Poise rig's rest, armature space (metres)."""
    return {b.name: (np.array(b.head_local), np.array(b.tail_local)) for b in rig.data.bones}


def make_armature(context, name, specs, location=(0.0, 0.0, 0.0), turn_z=0.0):
    """An armature from specs [(name, parent or None, head, tail, roll in
    degrees)], its rest turned by `turn_z` degrees about Z at the origin,
    placed at `location`."""
    data = bpy.data.armatures.new(name)
    obj = bpy.data.objects.new(name, data)
    obj.location = location
    context.collection.objects.link(obj)
    turn = Matrix.Rotation(math.radians(turn_z), 3, 'Z')
    view_layer = context.view_layer
    previous = view_layer.objects.active
    view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode='EDIT')
    try:
        for bone_name, parent, head, tail, roll in specs:
            bone = data.edit_bones.new(bone_name)
            bone.head = turn @ Vector(tuple(head))
            bone.tail = turn @ Vector(tuple(tail))
            bone.roll = math.radians(roll)
            if parent:
                bone.parent = data.edit_bones[parent]
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')
        view_layer.objects.active = previous
    return obj


def _lerp(a, b, t):
    return np.asarray(a) + (np.asarray(b) - np.asarray(a)) * t


def _turned(point, pivot, degrees):
    """`point` turned about the world Y axis at `pivot` (an A-pose arm)."""
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    d = np.asarray(point) - pivot
    return pivot + np.array([c * d[0] + s * d[2], d[1], -s * d[0] + c * d[2]])


def _body(rest, scale, apose_degrees=0.0, knee_drop=0.0):
    """Scaled joint positions of the rig's rest; the arms (with their hands)
    lowered by `apose_degrees` at the shoulders; the knees `knee_drop` metres
    lower (a longer thigh and a shorter shin: other leg proportions, the same
    leg length)."""
    p = {j: scale * head for j, (head, _) in rest.items()}
    t = {j: scale * tail for j, (_, tail) in rest.items()}
    for side in ("Left", "Right"):
        p[side + "Leg"] = p[side + "Leg"] - [0.0, 0.0, knee_drop]
        t[side + "UpLeg"] = p[side + "Leg"]
    for side, sign in (("Left", 1.0), ("Right", -1.0)):
        pivot = p[side + "Arm"]
        for j in ("Arm", "ForeArm", "Hand"):
            p[side + j] = _turned(p[side + j], pivot, sign * apose_degrees)
            t[side + j] = _turned(t[side + j], pivot, sign * apose_degrees)
    return p, t


def mixamo_apose(context, rig, scale=1.06, location=(1.5, 0.0, 0.0)):
    """Mixamo names (mixamorig:), arms 45 degrees down (A-pose), a 3-bone spine
    and a neck, clavicles, toes and end bones; rolls as an FBX import leaves
    them (various)."""
    p, t = _body(rig_rest(rig), scale, apose_degrees=45.0)
    m = "mixamorig:"
    hips, chest, head = p["Hips"], p["Spine"], p["Head"]
    specs = [
        (m + "Hips", None, hips, _lerp(hips, chest, 1 / 3), 0),
        (m + "Spine", m + "Hips", _lerp(hips, chest, 1 / 3), _lerp(hips, chest, 2 / 3), 0),
        (m + "Spine1", m + "Spine", _lerp(hips, chest, 2 / 3), chest, 0),
        (m + "Spine2", m + "Spine1", chest, _lerp(chest, head, 0.6), 0),
        (m + "Neck", m + "Spine2", _lerp(chest, head, 0.6), head, 0),
        (m + "Head", m + "Neck", head, t["Head"], 0),
        (m + "HeadTop_End", m + "Head", t["Head"], t["Head"] + [0, 0, 0.04], 0),
    ]
    for side, sign in (("Left", 1.0), ("Right", -1.0)):
        arm, fore, hand, tip = p[side + "Arm"], p[side + "ForeArm"], p[side + "Hand"], \
            t[side + "Hand"]
        knuckle = _lerp(hand, tip, 0.5)
        specs += [
            (m + side + "Shoulder", m + "Spine2", _lerp(chest, arm, 0.15) + [0, 0, 0.04], arm,
             sign * 30),
            (m + side + "Arm", m + side + "Shoulder", arm, fore, sign * 90),
            (m + side + "ForeArm", m + side + "Arm", fore, hand, sign * 60),
            (m + side + "Hand", m + side + "ForeArm", hand, knuckle, -sign * 20),
            (m + side + "HandMiddle1", m + side + "Hand", knuckle, tip, 0),
        ]
        up, knee, ankle, toe = (p[side + "UpLeg"], p[side + "Leg"], p[side + "Foot"],
                                t[side + "Foot"])
        ball = _lerp(ankle, toe, 0.65)
        specs += [
            (m + side + "UpLeg", m + "Hips", up, knee, sign * 5),
            (m + side + "Leg", m + side + "UpLeg", knee, ankle, sign * 10),
            (m + side + "Foot", m + side + "Leg", ankle, ball, 0),
            (m + side + "ToeBase", m + side + "Foot", ball, toe, 0),
            (m + side + "Toe_End", m + side + "ToeBase", toe, toe + [0, -0.03, 0], 0),
        ]
    return make_armature(context, "MixamoAPose", specs, location)


def unreal_with_rolls(context, rig, scale=0.94, location=(-1.5, 0.5, 0.0), knee_drop=0.03):
    """Unreal mannequin names, a root bone on the floor under the pelvis, a
    3-bone spine, neck, clavicles, twist bones off the chain, balls of the
    feet; the mannequin's rolls; turned to face +Y; the knees 3 cm lower than
    the rig's (its feet slide unless re-planted)."""
    p, t = _body(rig_rest(rig), scale, knee_drop=knee_drop)
    hips, chest, head = p["Hips"], p["Spine"], p["Head"]
    ground = np.array([hips[0], hips[1], 0.0])
    specs = [
        ("root", None, ground, ground + [0, 0.25, 0], 0),
        ("pelvis", "root", hips, _lerp(hips, chest, 0.25), 90),
        ("spine_01", "pelvis", _lerp(hips, chest, 0.25), _lerp(hips, chest, 0.55), 90),
        ("spine_02", "spine_01", _lerp(hips, chest, 0.55), chest, 90),
        ("spine_03", "spine_02", chest, _lerp(chest, head, 0.55), 90),
        ("neck_01", "spine_03", _lerp(chest, head, 0.55), head, 90),
        ("head", "neck_01", head, t["Head"], 90),
    ]
    for side, s, sign in (("Left", "l", 1.0), ("Right", "r", -1.0)):
        arm, fore, hand, tip = p[side + "Arm"], p[side + "ForeArm"], p[side + "Hand"], \
            t[side + "Hand"]
        knuckle = _lerp(hand, tip, 0.45)
        specs += [
            ("clavicle_" + s, "spine_03", _lerp(chest, arm, 0.1), arm, sign * -100),
            ("upperarm_" + s, "clavicle_" + s, arm, fore, sign * -170),
            ("upperarm_twist_01_" + s, "upperarm_" + s, _lerp(arm, fore, 0.5), fore,
             sign * -170),
            ("lowerarm_" + s, "upperarm_" + s, fore, hand, sign * 120),
            ("hand_" + s, "lowerarm_" + s, hand, knuckle, sign * 180),
            ("middle_01_" + s, "hand_" + s, knuckle, tip, sign * 180),
        ]
        up, knee, ankle, toe = (p[side + "UpLeg"], p[side + "Leg"], p[side + "Foot"],
                                t[side + "Foot"])
        ball = _lerp(ankle, toe, 0.7)
        specs += [
            ("thigh_" + s, "pelvis", up, knee, sign * 175),
            ("thigh_twist_01_" + s, "thigh_" + s, _lerp(up, knee, 0.4), knee, sign * 175),
            ("calf_" + s, "thigh_" + s, knee, ankle, sign * -5),
            ("foot_" + s, "calf_" + s, ankle, ball, sign * 95),
            ("ball_" + s, "foot_" + s, ball, toe, sign * 90),
        ]
    return make_armature(context, "UnrealRolls", specs, location, turn_z=180.0)


def four_bone_spine(context, rig, scale=1.1, location=(0.0, 2.0, 0.0), knee_drop=-0.03):
    """Generic names (Pelvis, Spine1-4, L_UpperArm, R_Calf, ...): a 4-bone
    spine, the arms straight on the chest (no clavicles), the head on the
    chest (no neck). Arms in XYZ Euler, legs in ZXY, the shins in YZX with
    their twist (Y) locked; the knees 3 cm higher than the rig's; the
    object's location is keyed (its root motion goes there)."""
    p, t = _body(rig_rest(rig), scale, knee_drop=knee_drop)
    hips, chest, head = p["Hips"], p["Spine"], p["Head"]
    cuts = [_lerp(hips, chest, t_) for t_ in (0.0, 0.2, 0.2 + 0.8 / 3, 0.2 + 1.6 / 3, 1.0)]
    specs = [
        ("Pelvis", None, cuts[0], cuts[1], 0),
        ("Spine1", "Pelvis", cuts[1], cuts[2], 0),
        ("Spine2", "Spine1", cuts[2], cuts[3], 0),
        ("Spine3", "Spine2", cuts[3], cuts[4], 0),
        # Spine4 is the chest: it starts where the rig's Spine joint is.
        ("Spine4", "Spine3", chest, _lerp(chest, head, 0.9), 0),
    ]
    specs.append(("Head", "Spine4", head, t["Head"], 0))
    for side, s in (("Left", "L"), ("Right", "R")):
        specs += [
            (s + "_UpperArm", "Spine4", p[side + "Arm"], p[side + "ForeArm"], 0),
            (s + "_LowerArm", s + "_UpperArm", p[side + "ForeArm"], p[side + "Hand"], 0),
            (s + "_Hand", s + "_LowerArm", p[side + "Hand"], t[side + "Hand"], 0),
            (s + "_Thigh", "Pelvis", p[side + "UpLeg"], p[side + "Leg"], 0),
            (s + "_Calf", s + "_Thigh", p[side + "Leg"], p[side + "Foot"], 0),
            (s + "_Foot", s + "_Calf", p[side + "Foot"],
             _lerp(p[side + "Foot"], t[side + "Foot"], 0.7), 0),
            (s + "_Toe", s + "_Foot", _lerp(p[side + "Foot"], t[side + "Foot"], 0.7),
             t[side + "Foot"], 0),
        ]
    obj = make_armature(context, "FourBoneSpine", specs, location)
    for pb in obj.pose.bones:
        if pb.name.endswith(("UpperArm", "LowerArm", "Hand")):
            pb.rotation_mode = 'XYZ'
        elif pb.name.endswith(("Thigh", "Foot")):
            pb.rotation_mode = 'ZXY'
        elif pb.name.endswith("Calf"):
            pb.rotation_mode = 'YZX'
            pb.lock_rotation[1] = True
    # Keyed object location: the target is set up to move as an object.
    obj.keyframe_insert("location", frame=1)
    obj.keyframe_insert("location", frame=2)
    return obj


def generate_rigify(context, location=(1.5, 0.0, 0.0)):
    """Rigify's human metarig, generated; the metarig removed. Returns the
    generated rig."""
    import addon_utils
    addon_utils.enable("rigify", default_set=True)
    check(hasattr(bpy.ops.pose, "rigify_generate"),
          "Blender's bundled Rigify add-on could not be enabled")
    before = set(bpy.data.objects)
    bpy.ops.object.armature_human_metarig_add()
    meta = context.view_layer.objects.active
    meta.location = location
    bpy.ops.pose.rigify_generate()
    made = [o for o in bpy.data.objects if o not in before and o.type == 'ARMATURE'
            and o != meta]
    check(len(made) == 1, "Rigify generated %d armatures" % len(made))
    bpy.data.objects.remove(meta)
    bpy.ops.object.mode_set(mode='OBJECT') if context.mode != 'OBJECT' else None
    return made[0]
