"""How good a bake is, in words an animator can judge: COM tracking, and the
gait measures of the core (gait_metrics.h: skating over contact frames, steps
per metre, swing clearance, lowest foot) against what captured motion
measures (native/paths/gait_reference.json). numpy only."""

import math

import numpy as np


def com_error_cm(com, target):
    """(mean, max) distance between two COM tracks (N, 3), centimetres."""
    d = np.linalg.norm(np.asarray(com) - np.asarray(target), axis=-1)
    return float(d.mean() * 100.0), float(d.max() * 100.0)


def steps_reference(reference, speed):
    """Captured steps per metre at `speed` (None beyond the captured speeds)."""
    bins = (reference or {}).get("steps_per_m", [])
    if not bins or speed > bins[-1]["speed_m_s"] + 0.3:
        return None
    return float(np.interp(speed, [b["speed_m_s"] for b in bins],
                           [b["steps_per_m"] for b in bins]))


def _number(value, fmt):
    return fmt % value if value is not None and math.isfinite(value) else "-"


def gait_report(gait, reference):
    """Short lines for the panel and the operator's report; `gait` is the
    dict `_poise.generate` returns (gait_metrics.h, and the path's moving
    speed, gait_evaluation.h MovingSpeed)."""
    walk = ((reference or {}).get("skating_cm_s") or {}).get("walk")
    speed = gait["moving_speed_m_s"]
    lines = []
    skate = "Skate %s cm/s" % _number(gait["skating_cm_s"], "%.0f")
    if walk is not None:
        skate += " (mocap %.0f)" % walk
    lines.append(skate)
    if speed > 0:
        steps = "Steps/m %s" % _number(gait["steps_per_m"], "%.1f")
        ref = steps_reference(reference, speed)
        if ref is not None:
            steps += " (mocap %.1f)" % ref
        lines.append(steps)
        lift = _number(gait["swing_clearance_cm"], "%.0f")
        lines.append("%d steps, lift %s cm" % (gait["contact_onsets"], lift))
    else:
        lines.append("Feet move %.1f cm/s" % gait["foot_motion_cm_s"])
    lines.append("Lowest foot %.1f cm" % gait["lowest_foot_cm"])
    return lines
