"""The Poise rig in the scene: an armature and the COM empty that drives it.

Adds both (Add COM rig), finds them from the active object and links them,
and holds what the bake, Extract COM and Import BVH share about the scene:
its frame rate, the armature's space and the world's, selecting what they
made, and print_report, the `report` they use when no operator calls them.

May use: models, rig_armature, rig_math, facing_arrow and bpy; never the bake,
Extract COM or Import BVH.
"""

import math

import bpy
import numpy as np

from . import facing_arrow, models, rig_armature
from .rig_armature import PoiseError
from .rig_math import JOINTS


def print_report(level, message):
    print("Poise %s: %s" % (level, message))


def scene_fps(scene):
    return scene.render.fps / scene.render.fps_base


def _matrix(obj):
    return np.array(obj.matrix_world, dtype=float)


def _to_local(matrix, points):
    inverse = np.linalg.inv(matrix)
    return points @ inverse[:3, :3].T + inverse[:3, 3]


def _to_world(matrix, points):
    return points @ matrix[:3, :3].T + matrix[:3, 3]


def find_rig(obj):
    """(armature, com_empty) for an active armature or COM empty; either may be None."""
    if obj is None:
        return None, None
    if obj.type == 'ARMATURE':
        return obj, obj.poise.com_empty
    if obj.type == 'EMPTY':
        return obj.poise.armature, obj
    return None, None


def _select_only(context, obj):
    """Selects `obj` alone and makes it active, as Blender's add operators do."""
    for other in context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    context.view_layer.objects.active = obj


def _link(armature, empty):
    armature.poise.role = 'RIG'
    armature.poise.com_empty = empty
    empty.poise.role = 'COM'
    empty.poise.armature = armature


# --- Add COM rig ----------------------------------------------------------------------------

def _new_com_empty(context, name):
    """A COM empty (a sphere) with a child arrow that shows its facing: the
    arrow points along the empty's -Y, the way the rig faces at rest, so
    keying the empty's Z rotation visibly turns where the body will face.
    The arrow is hidden while the rotation is not keyed (facing_arrow.py):
    the body then faces its travel, which the arrow cannot show."""
    empty = bpy.data.objects.new(name, None)
    empty.empty_display_type = 'SPHERE'
    empty.empty_display_size = 0.08
    empty.show_in_front = True
    context.collection.objects.link(empty)
    arrow = bpy.data.objects.new(name + "_facing", None)
    arrow.empty_display_type = 'SINGLE_ARROW'
    arrow.empty_display_size = 0.35
    arrow.show_in_front = True
    arrow.rotation_euler = (math.pi / 2, 0.0, 0.0)  # its +Z along the parent's -Y
    arrow.parent = empty
    arrow.hide_select = True
    arrow.poise.role = facing_arrow.ROLE
    arrow.hide_viewport = True  # nothing keyed yet
    context.collection.objects.link(arrow)
    return empty


def add_com_rig(context, model_path="", name="PoiseRig", report=print_report):
    """Creates the rig armature (rest from the model) and its linked COM empty,
    placed at the 3D cursor. Returns (armature, empty)."""
    module = models._native()
    try:
        model = models.load_model(model_path)
        offsets, end_offsets = model.rest_offsets, model.end_offsets
        standing_root, standing_rot = model.standing_pose()
    except PoiseError as e:
        report('WARNING', "%s; using the default rig" % e)
        offsets, end_offsets = module.default_rig()
        standing_root = offsets[0]
        standing_rot = np.tile([1.0, 0.0, 0.0, 0.0], (len(JOINTS), 1))
    cursor = np.array(context.scene.cursor.location, dtype=float)
    # A rig already standing at the cursor: put the new one beside it (1 m
    # along X), not on top of it.
    taken = [np.array(o.matrix_world.translation) for o in context.scene.objects
             if o.type == 'ARMATURE' and o.poise.role == 'RIG']
    while any(np.linalg.norm(cursor[:2] - t[:2]) < 0.5 for t in taken):
        cursor[0] += 1.0
    # The COM of the pose the bake starts from, standing on the floor under
    # the rig's rest root.
    root = np.array([offsets[0][0], offsets[0][1], standing_root[2]])
    com = module.center_of_mass(offsets, end_offsets, root[None], standing_rot[None])[0]

    armature = rig_armature.create_armature(context, name, offsets, end_offsets,
                                            location=tuple(cursor))
    empty = _new_com_empty(context, name + "_COM")
    empty.location = tuple(cursor + com)
    _link(armature, empty)
    _select_only(context, empty)
    report('INFO', "Added %s and %s: animate the empty's location, then Bake"
           % (armature.name, empty.name))
    return armature, empty
