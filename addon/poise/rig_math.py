"""The rig's tables and numpy helpers on quaternions (w, x, y, z) and time.

No bpy here: these run the same in tests outside Blender. The tables mirror
native/include/poise/rig/rig.h (a blend test checks them against `_poise`).
They are written here rather than read from `_poise` because the add-on must
register, draw its panel and say how to build the native module when that
module is missing or built for another Python (native.py), and the Target
panel (target_ui.py) and the bone map read these tables when they are imported.
"""

import numpy as np

JOINTS = (
    "Hips", "Spine", "Head",
    "LeftArm", "LeftForeArm", "LeftHand",
    "RightArm", "RightForeArm", "RightHand",
    "LeftUpLeg", "LeftLeg", "LeftFoot",
    "RightUpLeg", "RightLeg", "RightFoot",
)
JOINT_COUNT = len(JOINTS)
PARENTS = (-1, 0, 1, 1, 3, 4, 1, 6, 7, 0, 9, 10, 0, 12, 13)
# The chain child that is each joint's tail; -1: an end point (end_offsets).
TAIL_CHILDREN = (1, 2, -1, 4, 5, -1, 7, 8, -1, 10, 11, -1, 13, 14, -1)
MASSES = (10.0, 20.0, 5.0, 2.0, 1.5, 0.5, 2.0, 1.5, 0.5, 5.0, 4.0, 0.5, 5.0, 4.0, 0.5)
FEET = (JOINTS.index("LeftFoot"), JOINTS.index("RightFoot"))
RIG_FPS = 30.0


def rest_heads_tails(offsets, end_offsets):
    """World rest positions of every joint (head) and tail, each (15, 3)."""
    offsets = np.asarray(offsets, dtype=float)
    end_offsets = np.asarray(end_offsets, dtype=float)
    heads = np.zeros((JOINT_COUNT, 3))
    for j, parent in enumerate(PARENTS):
        heads[j] = offsets[j] if parent < 0 else heads[parent] + offsets[j]
    tails = np.empty_like(heads)
    for j, child in enumerate(TAIL_CHILDREN):
        tails[j] = heads[j] + (offsets[child] if child >= 0 else end_offsets[j])
    return heads, tails


def offsets_from_heads_tails(heads, tails):
    """Inverse of rest_heads_tails: (offsets, end_offsets)."""
    heads = np.asarray(heads, dtype=float)
    tails = np.asarray(tails, dtype=float)
    offsets = np.empty_like(heads)
    end_offsets = np.zeros_like(heads)
    for j, parent in enumerate(PARENTS):
        offsets[j] = heads[j] if parent < 0 else heads[j] - heads[parent]
        if TAIL_CHILDREN[j] < 0:
            end_offsets[j] = tails[j] - heads[j]
    return offsets, end_offsets


def com_of_bones(heads, tails):
    """Mass-weighted mean of bone midpoints; heads/tails (..., 15, 3)."""
    masses = np.asarray(MASSES)
    mid = 0.5 * (np.asarray(heads) + np.asarray(tails))
    return np.tensordot(mid, masses, axes=([-2], [0])) / masses.sum()


def rotation_part(matrix):
    """The 3x3 rotation of a 4x4 (or 3x3) object matrix, scale removed."""
    m = np.asarray(matrix, dtype=float)[:3, :3]
    return m / np.linalg.norm(m, axis=0, keepdims=True)


def heading_of_matrix(rotation):
    """Heading (radians about Z, 0 facing -Y, pi/2 facing +X) of a 3x3
    rotation: where it turns the rig's rest forward, -Y (kinematics.h
    HeadingOf)."""
    forward = -np.asarray(rotation, dtype=float)[:3, 1]
    return float(np.arctan2(forward[0], -forward[1]))


def qmul(a, b):
    """Hamilton product of quaternion arrays (..., 4), broadcasting."""
    aw, ax, ay, az = np.moveaxis(np.asarray(a, dtype=float), -1, 0)
    bw, bx, by, bz = np.moveaxis(np.asarray(b, dtype=float), -1, 0)
    return np.stack((
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ), axis=-1)


def qconj(q):
    q = np.array(q, dtype=float)
    q[..., 1:] *= -1.0
    return q


def qnormalize(q):
    q = np.asarray(q, dtype=float)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def make_continuous(q):
    """Flips signs along axis 0 so consecutive quaternions have dot >= 0
    (keys then interpolate the short way round)."""
    q = np.array(q, dtype=float)
    for f in range(1, len(q)):
        flip = np.sum(q[f] * q[f - 1], axis=-1) < 0.0
        q[f][flip] *= -1.0
    return q
