"""The rig's tables and numpy helpers on quaternions (w, x, y, z) and time.

No bpy here: these run the same in tests outside Blender. The tables are the
core's (native/include/poise/rig/rig.h): the build writes them from the
_poise module into rig_tables.py (addon/write_rig_tables.py), as plain
Python so that the add-on registers and explains a missing native module.
"""

import numpy as np

try:
    from .rig_tables import JOINTS, MASSES, PARENTS, TAIL_CHILDREN
except ImportError as e:  # a checkout that was never built
    raise ImportError("Poise: addon/poise/rig_tables.py is missing; it is written by the build: "
                      "cmake --build build --target _poise (README.md, Install)") from e

JOINT_COUNT = len(JOINTS)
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
