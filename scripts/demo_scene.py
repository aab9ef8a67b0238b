"""The scripted 6 s scene of issue 4, shared by the demo, the blend tests and
the bake benchmark.

The COM empty walks 3 m forward (-Y, the rig's facing) at about 1.2 m/s,
stops for 1 s, then walks on while lowering the COM by 25 cm into a crouch.

build_suite_path() keys the empty along a path of the keyed path suite
(native/paths/suite.json) instead: its location and, where the path gives
the facing, its Z rotation, with Blender's Bezier keys.
"""

import json
import math
import os

import bpy
import numpy as np

CRUISE_SPEED = 1.2   # m/s
RAMP = 0.4           # s to reach or leave the cruise speed
FIRST_WALK_END = 2.9  # s: 1.2 * (2.9 - 0.4) = 3 m
STOP_END = 3.9        # s: one second standing still
CROUCH_DEPTH = 0.25   # m
CROUCH_TIME = (3.9, 5.0)
DURATION = 6.0        # s
KEY_INTERVAL = 0.2    # s between the empty's keys, as an animator would set them


def _smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def speed(t):
    """Forward speed (m/s) at time t (s)."""
    t = np.asarray(t, dtype=float)
    first = CRUISE_SPEED * np.minimum(_smoothstep(t / RAMP),
                                      _smoothstep((FIRST_WALK_END - t) / RAMP))
    first = np.where(t < FIRST_WALK_END, first, 0.0)
    second = np.where(t > STOP_END, CRUISE_SPEED * _smoothstep((t - STOP_END) / RAMP), 0.0)
    return first + second


def path(t, start, step=1.0 / 600.0):
    """COM positions (N, 3) at times t, starting at `start` (3,)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    fine = np.arange(0.0, max(t.max(), 0.0) + 2 * step, step)
    distance = np.concatenate([[0.0], np.cumsum(0.5 * (speed(fine[1:]) + speed(fine[:-1])) * step)])
    forward = np.interp(t, fine, distance)
    lower = CROUCH_DEPTH * _smoothstep((t - CROUCH_TIME[0]) / (CROUCH_TIME[1] - CROUCH_TIME[0]))
    out = np.tile(np.asarray(start, dtype=float), (len(t), 1))
    out[:, 1] -= forward
    out[:, 2] -= lower
    return out


def _action_io():
    """The enabled add-on's action module (a checkout's `poise`, or an
    installed extension's `bl_ext.<repo>.poise`)."""
    import importlib
    import sys
    for name in sorted(sys.modules):
        if name == "poise.action_io" or (name.startswith("bl_ext.") and
                                         name.endswith(".poise.action_io")):
            return sys.modules[name]
    return importlib.import_module("poise.action_io")


def key_path(empty, scene, start, duration=DURATION, key_interval=KEY_INTERVAL):
    """Keys the empty along the path (Bezier keys every key_interval seconds,
    written in bulk) and sets the scene range to cover `duration`."""
    fps = scene.render.fps / scene.render.fps_base
    times = np.arange(0.0, duration + 1e-9, key_interval)
    if times[-1] < duration - 1e-9:
        times = np.append(times, duration)
    points = path(times, start)
    frames = scene.frame_start + times * fps
    action_io = _action_io()
    action = action_io.new_action(empty.name + "Path", empty)
    bag = action_io.channelbag(action, empty)
    for i in range(3):
        action_io.write_fcurve(bag, "location", i, frames, points[:, i], "Object Transforms",
                               interpolation='BEZIER')
    action_io.set_action(empty, action)
    scene.frame_end = scene.frame_start + int(math.ceil(duration * fps - 1e-6))
    return frames


def build(context, fps=30, duration=DURATION, model_path=""):
    """A clean scene at `fps` with the COM rig and its keyed empty; returns
    (armature, empty)."""
    scene = context.scene
    for obj in list(scene.objects):
        if obj.type in {'MESH', 'ARMATURE', 'EMPTY'}:
            bpy.data.objects.remove(obj)
    scene.render.fps, scene.render.fps_base = int(fps), 1.0
    scene.frame_start = 1
    scene.frame_set(1)
    bpy.ops.poise.add_com_rig(model_path=model_path)
    empty = context.view_layer.objects.active
    armature = empty.poise.armature
    key_path(empty, scene, np.array(empty.location), duration=duration)
    return armature, empty


SUITE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "native", "paths",
                     "suite.json")


def build_suite_path(context, name, fps=30, model_path=""):
    """A clean scene with the COM rig, its empty keyed along suite path `name`
    (keys relative to where Add COM rig put the empty); returns (armature,
    empty)."""
    with open(SUITE) as f:
        paths = {p["name"]: p for p in json.load(f)["paths"]}
    if name not in paths:
        raise SystemExit("no path %r in %s (there are: %s)" % (name, SUITE, ", ".join(paths)))
    path = paths[name]
    armature, empty = build(context, fps=fps, duration=1.0, model_path=model_path)
    scene = context.scene
    start = np.array(empty.location)
    empty.animation_data.action = bpy.data.actions.new(empty.name + "Path")
    for key in path["keys"]:
        frame = scene.frame_start + key[0] * fps
        empty.location = tuple(start + np.array(key[1:4]))
        empty.keyframe_insert("location", frame=frame)
        if path.get("facing"):
            empty.rotation_euler = (0.0, 0.0, math.radians(key[4]))
            empty.keyframe_insert("rotation_euler", index=2, frame=frame)
    scene.frame_end = scene.frame_start + int(math.ceil(path["keys"][-1][0] * fps - 1e-6))
    return armature, empty


# The path `poise bench` generates: walks at 0.8-1.6 m/s, turns, stops and
# crouches, a key every 4 s (what an animator keys, at the speeds the model
# walks; the demo path runs for most of a long bake).
WANDER_SPEEDS = (1.2, 1.6, 0.0, 0.8, 1.3, 0.0)


def key_wander(empty, first_frame, frames):
    """Keys the empty along a wander of `frames` frames at 30 fps (the bake
    benchmarks' path), replacing its location keys."""
    start = np.array(empty.location)
    at, heading, keys = start.copy(), 0.0, [(0.0, start.copy())]
    i = 0
    while keys[-1][0] < frames / 30.0 + 4.0:
        heading += 0.7 * ((i % 3) - 1)
        step = np.array([math.sin(heading), -math.cos(heading), 0.0]) * WANDER_SPEEDS[i % 6]
        at = at + 4.0 * step
        at[2] = start[2] - (0.15 if i % 5 == 3 else 0.0)
        keys.append((keys[-1][0] + 4.0, at.copy()))
        i += 1
    action_io = _action_io()
    bag = action_io.channelbag(empty.animation_data.action, empty)
    action_io.remove_fcurves(bag, {fc.data_path for fc in action_io.fcurves(empty)})
    for axis in range(3):
        action_io.write_fcurve(bag, "location", axis, [first_frame + t * 30.0 for t, _ in keys],
                               [p[axis] for _, p in keys], "Object Transforms",
                               interpolation='BEZIER')
