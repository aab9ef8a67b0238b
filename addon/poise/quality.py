"""How good a bake is: COM tracking error and foot skating (numpy only)."""

import numpy as np

from .rig_math import FEET

# A foot counts as planted while its toe tip is this close to the floor (m).
CONTACT_HEIGHT = 0.03


def com_error_cm(com, target):
    """(mean, max) distance between two COM tracks (N, 3), centimetres."""
    d = np.linalg.norm(np.asarray(com) - np.asarray(target), axis=-1)
    return float(d.mean() * 100.0), float(d.max() * 100.0)


def foot_skating_cm_per_s(tails, fps, floor=0.0):
    """Mean horizontal speed (cm/s) of the toe tips while they are planted:
    over pairs of consecutive frames where the toe is below floor +
    CONTACT_HEIGHT in both. 0 when a foot is never planted. tails (N, 15, 3)
    in world space, Z up."""
    tails = np.asarray(tails)
    speeds = []
    for foot in FEET:
        toe = tails[:, foot]
        low = toe[:, 2] < floor + CONTACT_HEIGHT
        both = low[1:] & low[:-1]
        step = np.linalg.norm(np.diff(toe[:, :2], axis=0), axis=-1)
        speeds.append(step[both] * fps)
    speeds = np.concatenate(speeds)
    return float(speeds.mean() * 100.0) if len(speeds) else 0.0


def lowest_foot_height(joints, tails):
    """Per frame, the lowest of the feet's joints and toe tips (N,), metres."""
    points = np.concatenate([np.asarray(joints)[:, list(FEET)], np.asarray(tails)[:, list(FEET)]],
                            axis=1)
    return points[:, :, 2].min(axis=1)
