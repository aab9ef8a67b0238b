"""The measures of a bake onto a target armature (issue 20), taken from what
Blender evaluates (pose bones after frame_set), independently of the core:

- joints: the mapped bones' world heads, brought back to the Poise rig's
  size (the inverse of the bake's root scaling, about the same ground point)
  against the Poise rig's joints: mean distance;
- flips: per mapped bone, how far its world rotation turns from one half
  frame to the next (between keys, where a quaternion of the wrong sign or
  an Euler angle wrapping round turns a bone the long way), against how far
  its rig joint's turns;
- skating: the gait measure (gait_metrics.h: the lower of ankle and toe end,
  in contact under 2.5 cm in this frame and the next, its horizontal speed)
  of the target's feet at the rig's size, against the Poise rig's;
- COM: the target's centre of mass with the rig's masses on its mapped
  segments, against the COM empty's path scaled as the root was;
- rest: every bone's rest matrices and head and tail, to compare exactly.
"""

import bpy
import numpy as np

from poise import rig_math, target_map

CONTACT_HEIGHT = 0.025  # m, gait_metrics.h


def rest_snapshot(obj):
    """Every bone's rest (matrix_local, head_local, tail_local, length, roll
    through matrix_local), as exact tuples."""
    return {b.name: (tuple(v for row in b.matrix_local for v in row), tuple(b.head_local),
                     tuple(b.tail_local), b.length, b.use_connect,
                     b.parent.name if b.parent else None) for b in obj.data.bones}


def sample(obj, frames, names):
    """{bone: (heads (N, 3), tails (N, 3), world quaternions (N, 4))} of the
    pose bones `names` of `obj` at (fractional) `frames`, world space."""
    scene = bpy.context.scene
    current = scene.frame_current
    out = {n: ([], [], []) for n in names}
    try:
        for frame in frames:
            whole = int(np.floor(frame))
            scene.frame_set(whole, subframe=float(frame - whole))
            world = obj.matrix_world
            for n in names:
                pb = obj.pose.bones[n]
                m = world @ pb.matrix
                out[n][0].append(tuple(m.translation))
                out[n][1].append(tuple(world @ pb.tail))
                out[n][2].append(tuple(m.to_quaternion().normalized()))
    finally:
        scene.frame_set(current)
    return {n: tuple(np.array(v) for v in values) for n, values in out.items()}


def joint_tracks(obj, frames, joints, tails):
    """(heads (N, 15, 3), ends (N, 15, 3), rotations (N, 15, 4)) of a target
    for the rig's joints: the mapped bones' heads, each joint's end (the next
    joint's head, or the end point), their world rotations."""
    names = set(joints[j] for j in rig_math.JOINTS)
    for j in target_map.END_JOINTS:
        point = tails.get(j, "")
        if point:
            names.add(point[:-len(target_map.END_SUFFIX)]
                      if point.endswith(target_map.END_SUFFIX) else point)
    tracks = sample(obj, frames, sorted(names))
    heads = np.stack([tracks[joints[j]][0] for j in rig_math.JOINTS], axis=1)
    rotations = np.stack([tracks[joints[j]][2] for j in rig_math.JOINTS], axis=1)
    ends = np.empty_like(heads)
    for k, j in enumerate(rig_math.JOINTS):
        child = rig_math.TAIL_CHILDREN[k]
        if child >= 0:
            ends[:, k] = heads[:, child]
            continue
        point = tails.get(j, "")
        if not point:
            ends[:, k] = tracks[joints[j]][1]
        elif point.endswith(target_map.END_SUFFIX):
            ends[:, k] = tracks[point[:-len(target_map.END_SUFFIX)]][1]
        else:
            ends[:, k] = tracks[point][0]
    return heads, ends, rotations


def rig_tracks(rig, frames):
    """The Poise rig's own (heads, tails, rotations) per joint, world."""
    tracks = sample(rig, frames, rig_math.JOINTS)
    return tuple(np.stack([tracks[j][i] for j in rig_math.JOINTS], axis=1) for i in range(3))


def to_rig_size(points, rig, scaling):
    """World points of the target -> the rig's space and size: the inverse of
    the root scaling (target_retarget.h TargetScaling)."""
    inverse = np.linalg.inv(np.array(rig.matrix_world))
    p = np.asarray(points) @ inverse[:3, :3].T + inverse[:3, 3]
    origin, s = np.asarray(scaling["origin"]), scaling["scale"]
    out = p.copy()
    out[..., :2] = origin + (p[..., :2] - origin) / s
    out[..., 2] = scaling["rig_hips_height"] + (p[..., 2] - scaling["target_hips_height"]) / s
    return out


def from_rig_size(points, rig, scaling):
    """Inverse of to_rig_size: rig-space points of the rig's size -> the
    target's size, world."""
    origin, s = np.asarray(scaling["origin"]), scaling["scale"]
    p = np.asarray(points, dtype=float).copy()
    out = p.copy()
    out[..., :2] = origin + s * (p[..., :2] - origin)
    out[..., 2] = scaling["target_hips_height"] + s * (p[..., 2] - scaling["rig_hips_height"])
    m = np.array(rig.matrix_world)
    return out @ m[:3, :3].T + m[:3, 3]


def skating_cm_s(ankles, toes, fps):
    """The gait measure's skating (cm/s) of feet (N, 2, 3) ankles and toes."""
    feet = np.stack([ankles, toes], axis=2)  # (N, 2 feet, 2 points, 3)
    lowest = feet[:, :, :, 2].argmin(axis=2)
    low = feet[:, :, :, 2].min(axis=2) < CONTACT_HEIGHT
    contact = low & np.concatenate([low[1:], low[-1:]])
    speeds = []
    for side in range(2):
        pairs = [k for k in range(len(feet) - 1) if contact[k, side]]
        if pairs:
            step = [np.linalg.norm(feet[k + 1, side, lowest[k, side], :2]
                                   - feet[k, side, lowest[k, side], :2]) * fps for k in pairs]
            speeds.append(np.mean(step) * 100)
    return float(np.mean(speeds)) if speeds else 0.0


def com(heads, ends):
    """COM (N, 3) with the rig's masses at the segments' midpoints."""
    masses = np.array(rig_math.MASSES)
    mid = 0.5 * (heads + ends)
    return np.tensordot(mid, masses, axes=([1], [0])) / masses.sum()


def turn_degrees(rotations):
    """(N - 1, J) how far each rotation turns from one frame to the next."""
    dot = np.abs(np.sum(rotations[1:] * rotations[:-1], axis=-1))
    return np.degrees(2 * np.arccos(np.clip(dot, 0.0, 1.0)))


def leg_length(obj, joints):
    """Thigh plus shin, both sides' mean, from the rest (metres)."""
    bones = obj.data.bones
    total = 0.0
    for side in ("Left", "Right"):
        up, knee, ankle = (np.array(bones[joints[side + j]].head_local)
                           for j in ("UpLeg", "Leg", "Foot"))
        total += np.linalg.norm(knee - up) + np.linalg.norm(ankle - knee)
    return total / 2
