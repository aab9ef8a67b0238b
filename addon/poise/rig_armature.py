"""The rig as a Blender armature: building it, reading its rest, converting poses.

Conventions (see native/include/poise/rig/rig.h): at rest every rig joint frame is
parallel to the world, so a bone's rest rotation Rest_j (bone.matrix_local,
armature space) only reflects how Blender orients bones (Y along the bone).
For a rig local rotation L_j the pose bone's quaternion is

    basis_j = Rest_j^-1 * L_j * Rest_j

and the root is Hips.location = Rest_hips^-1 * (root_position - rest_head_hips).
Every position here is in armature space; the caller handles matrix_world.
"""

import bpy
import numpy as np

from . import rig_math
from .rig_math import JOINTS, PARENTS, TAIL_CHILDREN


class PoiseError(Exception):
    """A user-facing failure: the message says what is wrong and what to do."""


def create_armature(context, name, offsets, end_offsets, location=(0.0, 0.0, 0.0)):
    """A new armature object on the rig (T-pose), linked to the active collection."""
    heads, tails = rig_math.rest_heads_tails(offsets, end_offsets)
    short = [JOINTS[j] for j in range(len(JOINTS)) if np.linalg.norm(tails[j] - heads[j]) < 1e-4]
    if short:
        raise PoiseError("Cannot build the rig: bones %s have no length" % ", ".join(short))
    data = bpy.data.armatures.new(name)
    data.display_type = 'OCTAHEDRAL'
    obj = bpy.data.objects.new(name, data)
    obj.location = location
    obj.show_in_front = True
    context.collection.objects.link(obj)

    view_layer = context.view_layer
    previous_active = view_layer.objects.active
    view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode='EDIT')
    try:
        bones = []
        for j, joint in enumerate(JOINTS):
            bone = data.edit_bones.new(joint)
            bone.head = heads[j]
            bone.tail = tails[j]
            bone.roll = 0.0
            parent = PARENTS[j]
            if parent >= 0:
                bone.parent = bones[parent]
                # Connected where the parent's tail *is* this joint (display only).
                bone.use_connect = TAIL_CHILDREN[parent] == j
            bones.append(bone)
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')
        view_layer.objects.active = previous_active
    for pose_bone in obj.pose.bones:
        pose_bone.rotation_mode = 'QUATERNION'
    return obj


def check_rig(obj):
    """Raises PoiseError unless `obj` is an armature with the rig's bones and hierarchy."""
    if obj is None or obj.type != 'ARMATURE':
        raise PoiseError("Select a Poise armature (Add COM rig creates one)")
    bones = obj.data.bones
    missing = [j for j in JOINTS if j not in bones]
    if missing:
        raise PoiseError("Armature '%s' is not a Poise rig: it has no bones %s. "
                         "Use Add COM rig or Import BVH to make one"
                         % (obj.name, ", ".join(missing)))
    for j, joint in enumerate(JOINTS):
        parent = bones[joint].parent
        expected = JOINTS[PARENTS[j]] if PARENTS[j] >= 0 else None
        if (parent.name if parent else None) != expected:
            raise PoiseError("Armature '%s' is not a Poise rig: bone %s has parent %s, "
                             "expected %s" % (obj.name, joint,
                                              parent.name if parent else "none", expected))


class RestFrame:
    """Rest data of a rig armature: offsets, heads and the rest quaternions."""

    def __init__(self, obj):
        check_rig(obj)
        bones = obj.data.bones
        self.heads = np.array([bones[j].head_local for j in JOINTS], dtype=float)
        self.tails = np.array([bones[j].tail_local for j in JOINTS], dtype=float)
        self.offsets, self.end_offsets = rig_math.offsets_from_heads_tails(self.heads,
                                                                           self.tails)
        self.rest_quats = np.array([tuple(bones[j].matrix_local.to_quaternion())
                                    for j in JOINTS], dtype=float)
        self.hips_rest = np.array(bones[JOINTS[0]].matrix_local.to_3x3(), dtype=float)

    def to_pose_bones(self, root, rotations):
        """Rig (root (N, 3), rotations (N, 15, 4)) -> (Hips location (N, 3),
        pose-bone quaternions (N, 15, 4), continuous in sign)."""
        rest = self.rest_quats[None, :, :]
        basis = rig_math.qmul(rig_math.qmul(rig_math.qconj(rest), rotations), rest)
        location = (np.asarray(root) - self.heads[0]) @ self.hips_rest  # Rest^T (root - head)
        return location, rig_math.make_continuous(rig_math.qnormalize(basis))

    def from_pose_bones(self, location, basis):
        """Inverse of to_pose_bones."""
        rest = self.rest_quats[None, :, :]
        rotations = rig_math.qmul(rig_math.qmul(rest, basis), rig_math.qconj(rest))
        root = self.heads[0] + np.asarray(location) @ self.hips_rest.T
        return root, rig_math.qnormalize(rotations)

    def max_difference(self, offsets, end_offsets):
        """Largest difference (metres) between this rest and a rig skeleton."""
        ends = [j for j in range(len(JOINTS)) if TAIL_CHILDREN[j] < 0]
        diff = np.abs(self.offsets - np.asarray(offsets)).max()
        diff_end = np.abs(self.end_offsets[ends] - np.asarray(end_offsets)[ends]).max()
        return float(max(diff, diff_end))


def bone_path(joint, prop):
    return 'pose.bones["%s"].%s' % (joint, prop)


def pose_bone_positions(obj):
    """(heads, tails) (15, 3) of the evaluated pose, armature space."""
    heads = np.array([obj.pose.bones[j].head for j in JOINTS], dtype=float)
    tails = np.array([obj.pose.bones[j].tail for j in JOINTS], dtype=float)
    return heads, tails
