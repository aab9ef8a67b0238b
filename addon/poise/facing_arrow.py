"""The COM empty's facing arrow: shown only while the empty's rotation is keyed.

A bake faces the empty's keyed rotation about Z; with the rotation unkeyed
the body faces its direction of travel, which a child arrow of the empty
cannot show (it would keep pointing -Y while the body turns with the path).
So the arrow is drawn only when it tells the truth: a handler after each
depsgraph update hides it when the empty's rotation has no F-curve (the
panel then says "Facing: travel") and shows it again once one is keyed.
"""

import bpy

from . import action_io

ROLE = 'FACING'


def arrow_of(empty):
    """The facing arrow of a COM empty, or None. Arrows made before they had
    a role are found by what Add COM rig made them: a child single arrow
    named after the empty."""
    for child in empty.children:
        if child.poise.role == ROLE:
            return child
    for child in empty.children:
        if (child.type == 'EMPTY' and child.empty_display_type == 'SINGLE_ARROW'
                and child.name.startswith(empty.name + "_facing")):
            return child
    return None


def sync(empty):
    """Shows the empty's arrow when its rotation is keyed, hides it when not
    (writes only what changes, so an update it causes changes nothing)."""
    arrow = arrow_of(empty)
    if arrow is None or arrow.library is not None:
        return
    hidden = not action_io.is_rotation_keyed(empty)
    if arrow.hide_viewport != hidden:
        arrow.hide_viewport = hidden


def _com_empties():
    return [obj for obj in bpy.data.objects
            if obj.type == 'EMPTY' and obj.poise.role == 'COM' and obj.library is None]


def sync_all():
    for empty in _com_empties():
        sync(empty)


@bpy.app.handlers.persistent
def _after_depsgraph_update(_scene, depsgraph):
    # Keying or deleting the rotation updates the empty or its action; any
    # other update (a mesh being moved) costs one type check per updated ID.
    actions = False
    for update in depsgraph.updates:
        data = getattr(update.id, "original", update.id)
        if isinstance(data, bpy.types.Action):
            actions = True
        elif (isinstance(data, bpy.types.Object) and data.type == 'EMPTY'
              and data.poise.role == 'COM'):
            sync(data)
    if actions:
        sync_all()


@bpy.app.handlers.persistent
def _after_load(*_args):
    sync_all()


_HANDLERS = ((bpy.app.handlers.depsgraph_update_post, _after_depsgraph_update),
             (bpy.app.handlers.load_post, _after_load))


def register():
    for handlers, function in _HANDLERS:
        handlers.append(function)


def unregister():
    for handlers, function in _HANDLERS:
        if function in handlers:
            handlers.remove(function)
