"""Reading and writing animation in bulk.

Keys are written with keyframe_points.add + foreach_set, never one
keyframe_insert at a time (more than 1000x slower on a 3000-frame bake).
"""

import bpy
import numpy as np

from .rig_armature import PoiseError, bone_path
from . import rig_math
from .rig_math import JOINTS

_CONSTANT, _LINEAR = 0, 1  # indices in Keyframe.interpolation
_ROTATION_PATHS = ("rotation_euler", "rotation_quaternion", "rotation_axis_angle",
                   "delta_rotation_euler", "delta_rotation_quaternion")


def write_fcurve(action, data_path, index, frames, values, group=None, constant=False):
    fcurve = action.fcurves.new(data_path, index=index, action_group=group or "")
    count = len(frames)
    points = fcurve.keyframe_points
    points.add(count)
    co = np.empty(2 * count, dtype=np.float32)
    co[0::2] = frames
    co[1::2] = values
    points.foreach_set("co", co)
    points.foreach_set("interpolation",
                       np.full(count, _CONSTANT if constant else _LINEAR, dtype=np.int32))
    fcurve.update()
    return fcurve


def build_rig_action(name, frames, location, basis):
    """A new action holding Hips location and every bone's quaternion at
    `frames`. On any failure the half-built action is removed."""
    action = bpy.data.actions.new(name)
    try:
        action.id_root = 'OBJECT'
        for i in range(3):
            write_fcurve(action, bone_path(JOINTS[0], "location"), i, frames,
                         location[:, i], JOINTS[0])
        for j, joint in enumerate(JOINTS):
            for i in range(4):
                write_fcurve(action, bone_path(joint, "rotation_quaternion"), i, frames,
                             basis[:, j, i], joint)
    except Exception:
        bpy.data.actions.remove(action)
        raise
    return action


def assign_action(obj, action, bake_prefix=None):
    """Makes `action` the active one; the previous action gets a fake user so
    that it is kept (saved with the file) rather than garbage-collected. With
    `bake_prefix`, older bakes (actions named so, other than the previous
    one) lose their fake user, so that bakes do not pile up: Blender frees
    them when the file is saved and reopened, as it does any unused action.
    Actions of other names (the user's own) are never touched."""
    anim = obj.animation_data or obj.animation_data_create()
    previous = anim.action
    if previous is not None and previous != action:
        previous.use_fake_user = True
    anim.action = action
    if bake_prefix:
        for other in bpy.data.actions:
            if (other not in (action, previous) and other.name.startswith(bake_prefix)
                    and other.use_fake_user):
                other.use_fake_user = False
    return previous


def _location_curves(obj):
    anim = obj.animation_data
    action = anim.action if anim else None
    curves = {}
    if action is not None:
        for fc in action.fcurves:
            if fc.data_path in ("location", "delta_location") and not fc.mute:
                curves[(fc.data_path, fc.array_index)] = fc
    return curves


def _needs_depsgraph(obj):
    anim = obj.animation_data
    return (obj.parent is not None or len(obj.constraints) > 0
            or (anim is not None and (len(anim.drivers) > 0 or len(anim.nla_tracks) > 0)))


def is_animated(obj):
    """True when the object's world location can change over time."""
    return bool(_location_curves(obj)) or _needs_depsgraph(obj)


def sample_world_location(scene, obj, frames):
    """World location of `obj` at (fractional) scene frames, (N, 3).

    An unparented, unconstrained object is evaluated from its F-curves
    directly (no scene update, nothing changes); anything else steps the
    scene through the frames and restores the current frame afterwards."""
    frames = np.asarray(frames, dtype=float)
    if not _needs_depsgraph(obj):
        curves = _location_curves(obj)
        out = np.empty((len(frames), 3))
        for i in range(3):
            for prop in ("location", "delta_location"):
                fc = curves.get((prop, i))
                if fc is None:
                    column = np.full(len(frames), getattr(obj, prop)[i])
                else:
                    column = np.fromiter((fc.evaluate(f) for f in frames), dtype=float,
                                         count=len(frames))
                out[:, i] = column if prop == "location" else out[:, i] + column
        return out
    frame, subframe = scene.frame_current, scene.frame_subframe
    out = np.empty((len(frames), 3))
    try:
        for k, f in enumerate(frames):
            whole = int(np.floor(f))
            scene.frame_set(whole, subframe=float(f - whole))
            out[k] = obj.matrix_world.translation
    finally:
        scene.frame_set(frame, subframe=subframe)
    return out


def is_rotation_keyed(obj):
    """True when the object's rotation is animated (an F-curve on any of its
    rotation channels that is not muted)."""
    anim = obj.animation_data
    action = anim.action if anim else None
    if action is None:
        return False
    return any(fc.data_path in _ROTATION_PATHS and not fc.mute for fc in action.fcurves)


def sample_world_heading(scene, obj, frames):
    """The world heading of `obj` (radians about Z, 0 facing -Y, pi/2 facing
    +X) at (fractional) scene frames, (N,), unwrapped. Evaluated from the
    F-curves when the object has no parent or constraint, else by stepping the
    scene (the current frame is restored)."""
    import mathutils

    frames = np.asarray(frames, dtype=float)
    out = np.empty(len(frames))
    if not _needs_depsgraph(obj):
        anim = obj.animation_data
        curves = {(fc.data_path, fc.array_index): fc for fc in anim.action.fcurves
                  if not fc.mute} if anim and anim.action else {}

        def value(path, index, f):
            fc = curves.get((path, index))
            return fc.evaluate(f) if fc is not None else getattr(obj, path)[index]

        for k, f in enumerate(frames):
            mode = obj.rotation_mode
            if mode == 'QUATERNION':
                q = mathutils.Quaternion([value("rotation_quaternion", i, f) for i in range(4)])
                m = q.normalized().to_matrix()
            elif mode == 'AXIS_ANGLE':
                a = [value("rotation_axis_angle", i, f) for i in range(4)]
                m = mathutils.Matrix.Rotation(a[0], 3, mathutils.Vector(a[1:]).normalized())
            else:
                m = mathutils.Euler([value("rotation_euler", i, f) for i in range(3)],
                                    mode).to_matrix()
            if mode not in ('QUATERNION', 'AXIS_ANGLE'):
                m = m @ mathutils.Euler([value("delta_rotation_euler", i, f)
                                         for i in range(3)], mode).to_matrix()
            out[k] = rig_math.heading_of_matrix(np.array(m))
    else:
        frame, subframe = scene.frame_current, scene.frame_subframe
        try:
            for k, f in enumerate(frames):
                whole = int(np.floor(f))
                scene.frame_set(whole, subframe=float(f - whole))
                rotation = np.array(obj.matrix_world.to_3x3().normalized())
                out[k] = rig_math.heading_of_matrix(rotation)
        finally:
            scene.frame_set(frame, subframe=subframe)
    return np.unwrap(out)


def write_location_keys(obj, frames, world_locations, action_name):
    """Replaces obj's location keys by keys at `frames` (obj must be unparented)."""
    if obj.parent is not None:
        raise PoiseError("COM empty '%s' has a parent: clear it (Alt+P) first" % obj.name)
    anim = obj.animation_data or obj.animation_data_create()
    if anim.action is None:
        anim.action = bpy.data.actions.new(action_name)
    action = anim.action
    for fc in [fc for fc in action.fcurves if fc.data_path == "location"]:
        action.fcurves.remove(fc)
    values = np.asarray(world_locations) - np.asarray(obj.delta_location)
    for i in range(3):
        write_fcurve(action, "location", i, frames, values[:, i], "Object Transforms")
    return action


def write_heading_keys(obj, frames, headings):
    """Replaces obj's rotation keys by Z rotation keys at `frames` (radians,
    the heading); the object is set to XYZ Euler rotation, X and Y at 0."""
    anim = obj.animation_data or obj.animation_data_create()
    action = anim.action
    for fc in [fc for fc in action.fcurves if fc.data_path in _ROTATION_PATHS]:
        action.fcurves.remove(fc)
    obj.rotation_mode = 'XYZ'
    obj.rotation_euler = (0.0, 0.0, float(headings[0]))
    write_fcurve(action, "rotation_euler", 2, frames, np.asarray(headings), "Object Transforms")
    return action
