"""Import BVH: a motion capture file read onto the Poise rig.

The native module reads the file (its skeleton's family and unit detected,
or given) and retargets it onto the rig's 15 joints at 30 fps; the clip
becomes a new armature with an action at the scene's frame rate, its feet
on the floor unless asked otherwise.

May use: models, scene_rig, action_io, rig_armature and bpy; never
the bake or Extract COM.
"""

import bpy
import numpy as np

from . import action_io, models, rig_armature, scene_rig
from .rig_armature import PoiseError
from .rig_math import RIG_FPS

UNIT_CHOICES = ('AUTO', 'm', 'cm', 'mm', 'in', 'cmu')


def import_bvh(context, filepath, source_units='AUTO', map_path="", update_scene_range=True,
               on_floor=True, report=scene_rig.print_report):
    """Reads a BVH (any skeleton the core supports) onto the rig as a new
    armature with an action starting at the scene's first frame. on_floor:
    the clip is moved up or down so its feet stand on the armature's floor
    (z = 0), whatever height the file's skeleton put them at. Returns the
    armature."""
    module = models._native()
    try:
        clip = module.import_bvh(bpy.path.abspath(filepath),
                                 None if source_units in ('', 'AUTO') else source_units,
                                 bpy.path.abspath(map_path) if map_path else None,
                                 on_floor=on_floor)
    except (ValueError, RuntimeError) as e:
        raise PoiseError(str(e)) from e
    scene = context.scene
    fps = scene_rig.scene_fps(scene)
    count30 = len(clip["root"])
    start = scene.frame_start
    count = module.frame_count_at(count30, RIG_FPS, fps, covering=True) \
        if abs(fps - RIG_FPS) > 1e-9 else count30
    frames = start + np.arange(count, dtype=float)
    root, rotations = clip["root"], clip["rotations"]
    if count != count30 or abs(fps - RIG_FPS) > 1e-9:
        root, rotations = module.resample(root, rotations, (frames - start) * RIG_FPS / fps)
    name = bpy.path.display_name_from_filepath(filepath) or "PoiseBVH"
    armature = rig_armature.create_armature(context, name, clip["rest_offsets"],
                                            clip["end_offsets"])
    try:
        rest = rig_armature.RestFrame(armature)
        location, basis = rest.to_pose_bones(root, rotations)
        action = action_io.build_rig_action(name, armature, frames, location, basis)
    except Exception:
        data = armature.data
        bpy.data.objects.remove(armature)
        bpy.data.armatures.remove(data)
        raise
    action_io.assign_action(armature, action)
    armature.poise.role = 'RIG'
    if update_scene_range:
        scene.frame_end = int(frames[-1])
    scene_rig._select_only(context, armature)
    report('INFO', "Imported %s (%s): %d frames" % (filepath, clip["family"], count))
    if on_floor and abs(clip["floor_shift_m"]) >= 0.005:
        report('INFO', "Put on the floor: moved %s by %.1f cm (its feet were %s it)"
               % ("up" if clip["floor_shift_m"] > 0 else "down", abs(clip["floor_shift_m"]) * 100,
                  "below" if clip["floor_shift_m"] > 0 else "above"))
    for line in clip["report"].splitlines()[1:]:
        report('INFO', line.strip())
    return armature
