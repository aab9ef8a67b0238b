"""Extract COM: an armature's action read back into the keys of its COM empty.

The COM of each frame of the action, and the body's facing, keyed on the
armature's COM empty (made when missing), so that the path can be edited and
baked again; for a capture whose proportions are not the model's, also a rig
of the model's body that follows the empty, with the path conformed to that
body (as `poise com --model-body`).

May use: models, scene_rig, action_io, facing_arrow, rig_armature and rig_math;
never the bake or Import BVH.
"""

import math

import numpy as np

from . import action_io, facing_arrow, models, rig_armature, rig_math, scene_rig
from .rig_armature import PoiseError


def armature_com_track(armature, frames):
    """World COM of the armature's action at `frames`, (N, 3)."""
    module = models._native()
    rest = rig_armature.RestFrame(armature)
    anim = armature.animation_data
    if anim is None or anim.action is None:
        raise PoiseError("Armature '%s' has no action: import a BVH or bake first"
                         % armature.name)
    location, basis = action_io.read_pose_track(armature, frames)
    root, rotations = rest.from_pose_bones(location, basis)
    local = module.center_of_mass(rest.offsets, rest.end_offsets, root, rotations)
    return scene_rig._to_world(scene_rig._matrix(armature), local)


def extract_com(context, armature=None, add_model_rig=True, conform=True, model_path="",
                report=scene_rig.print_report):
    """Writes the COM of the armature's action as location keys on its COM
    empty (created and linked when missing), and its facing as Z rotation
    keys, so that a re-bake keeps both. Returns the empty.

    add_model_rig: when the armature's proportions are not the model's (an
    imported BVH), also add a rig of the model's body beside it (the same
    floor) that follows this empty, or reuse the one an earlier extract
    added, and make it the active object: Bake then retargets the motion
    onto the body the model animates (and refuses to bake over the capture,
    see prepare_bake).
    conform: with such a rig, the path is the one the model's body makes of
    this motion, as `poise com --model-body` writes it (clip_ops.h
    ConformToSkeleton: the rotations kept, the root path scaled by the ratio
    of the leg lengths, on the floor), not the capture body's own: a COM
    keyed at the capture's height makes a taller body crouch."""
    if armature is None:
        armature, _ = scene_rig.find_rig(context.active_object)
    rig_armature.check_rig(armature)
    anim = armature.animation_data
    if anim is None or anim.action is None:
        raise PoiseError("Armature '%s' has no action to extract the COM from: "
                         "import a BVH or bake first" % armature.name)
    empty = armature.poise.com_empty
    if empty is not None and empty.parent is not None:
        raise PoiseError("COM empty '%s' has a parent: clear it (Alt+P) first" % empty.name)
    first, last = anim.action.frame_range
    frames = np.arange(int(math.floor(first)), int(math.ceil(last)) + 1, dtype=float)
    model = _model_body_for(armature, model_path, report) if add_model_rig else None
    module = models._native()
    rest = rig_armature.RestFrame(armature)
    location, basis = action_io.read_pose_track(armature, frames)
    root, rotations = rest.from_pose_bones(location, basis)
    offsets, end_offsets = rest.offsets, rest.end_offsets
    matrix = scene_rig._matrix(armature)
    conformed = None
    if model is not None and conform:
        conformed = module.conform_to_skeleton(offsets, end_offsets, root, rotations,
                                               model.rest_offsets, model.end_offsets)
        own_height = float(np.median(module.center_of_mass(offsets, end_offsets, root,
                                                           rotations)[:, 2]))
        offsets, end_offsets = model.rest_offsets, model.end_offsets
        root, rotations = conformed["root"], conformed["rotations"]
    com = scene_rig._to_world(matrix, module.center_of_mass(offsets, end_offsets, root, rotations))
    headings = (module.facing_headings(offsets, end_offsets, root, rotations)
                + rig_math.heading_of_matrix(rig_math.rotation_part(matrix)))

    created = empty is None
    if created:
        empty = scene_rig._new_com_empty(context, armature.name + "_COM")
        scene_rig._link(armature, empty)
    action_io.write_location_keys(empty, frames, com, empty.name + "Action")
    action_io.write_heading_keys(empty, frames, headings)
    facing_arrow.sync(empty)
    report('INFO', "%s COM empty '%s' with %d location and facing keys (frames %d-%d)"
           % ("Created" if created else "Updated", empty.name, len(frames), frames[0],
              frames[-1]))
    if conformed is not None:
        body_height = float(np.median(com[:, 2] - matrix[2, 3]))
        report('INFO', "Conformed the path to the model's body, as poise com --model-body "
               "does: the root path scaled by %.3f (legs %.3f m -> %.3f m), the COM at "
               "%.3f m instead of the capture's %.3f m" % (
                   conformed["leg_to_m"] / conformed["leg_from_m"], conformed["leg_from_m"],
                   conformed["leg_to_m"], body_height, own_height))
    if model is not None:
        rig = _model_rig_for(context, armature, empty, model, report)
        scene_rig._select_only(context, rig)
    return empty


def _model_body_for(armature, model_path, report):
    """The model whose body a rig for `armature` would have, or None when
    there is none (the model cannot be loaded, or the armature already has
    its proportions)."""
    try:
        model = models.load_model(model_path)
    except PoiseError as e:
        report('WARNING', "No rig of the model's body added: %s" % e)
        return None
    if rig_armature.RestFrame(armature).max_difference(model.rest_offsets,
                                                       model.end_offsets) <= 1e-3:
        return None
    return model


def _model_rig_for(context, armature, empty, model, report):
    """The model-body rig that follows `empty` (see extract_com): the one an
    earlier extract added, else a new one."""
    rig = empty.poise.armature
    if (rig is not None and rig != armature and rig.name in context.scene.objects and
            rig_armature.RestFrame(rig).max_difference(model.rest_offsets,
                                                       model.end_offsets) <= 1e-3):
        report('INFO', "'%s' follows '%s' and is selected: Bake puts this motion on it"
               % (rig.name, empty.name))
        return rig
    rig = rig_armature.create_armature(context, armature.name + "_Poise", model.rest_offsets,
                                       model.end_offsets,
                                       location=tuple(armature.matrix_world.translation))
    rig.poise.role = 'RIG'
    rig.poise.com_empty = empty
    empty.poise.armature = rig  # a bake from the empty drives the model's body
    report('INFO', "Added '%s', the model's body, following '%s', and selected it: Bake "
           "puts this motion on the body the model animates" % (rig.name, empty.name))
    return rig
