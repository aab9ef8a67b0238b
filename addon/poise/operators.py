"""Operators: thin wrappers that turn core's PoiseError into reports."""

import threading

import bpy
from bpy.props import BoolProperty, EnumProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from . import core, target_bake
from .properties import BAKE_SETTINGS, BakeSettings
from .rig_armature import PoiseError


def _run(operator, function, *args, **kwargs):
    """Calls function(..., report=...) and returns the operator result set."""
    def report(level, message):
        operator.report({level}, message)
    try:
        function(*args, report=report, **kwargs)
    except PoiseError as e:
        operator.report({'ERROR'}, str(e))
        return {'CANCELLED'}
    return {'FINISHED'}


def _object_mode(cls, context):
    if context.mode != 'OBJECT':
        cls.poll_message_set("Switch to Object Mode first")
        return False
    return True


class POISE_OT_add_com_rig(bpy.types.Operator):
    """Add the 15-joint Poise armature and the COM empty that drives it"""
    bl_idname = "poise.add_com_rig"
    bl_label = "Add COM Rig"
    bl_options = {'REGISTER', 'UNDO'}

    model_path: StringProperty(name="Model", subtype='FILE_PATH',
                               description="Model whose rig to build; empty: the shipped one")

    @classmethod
    def poll(cls, context):
        return _object_mode(cls, context)

    def execute(self, context):
        return _run(self, core.add_com_rig, context, model_path=self.model_path)


class POISE_OT_bake(BakeSettings, bpy.types.Operator):
    """Generate the armature's motion from its COM empty's path into a new action.
    From the UI the bake runs while Blender stays responsive: Esc cancels it and
    leaves the scene unchanged"""
    bl_idname = "poise.bake"
    bl_label = "Bake"
    bl_options = {'REGISTER', 'UNDO'}

    # Bakes running modally (from the UI); one at a time.
    running = 0

    target: StringProperty(
        name="Target", options={'SKIP_SAVE'},
        description="Armature to put the bake on as well (your character); empty: the Poise "
        "rig only. Not given: the Poise panel's Target")

    @classmethod
    def poll(cls, context):
        if not _object_mode(cls, context):
            return False
        if POISE_OT_bake.running:
            cls.poll_message_set("A bake is running: wait for it, or press Esc to cancel it")
            return False
        obj = context.active_object
        if obj is None or obj.type not in {'ARMATURE', 'EMPTY'}:
            cls.poll_message_set("Select the Poise armature or its COM empty")
            return False
        return True

    def settings(self, context):
        """Each bake setting: the caller's where it set one, else the scene's."""
        scene = context.scene.poise
        return {name: getattr(self, name) if self.properties.is_property_set(name)
                else getattr(scene, name) for name in BAKE_SETTINGS}

    def _arguments(self, context):
        s = self.settings(context)
        start = end = None
        if not s["use_scene_range"]:
            start, end = s["frame_start"], s["frame_end"]
        return dict(model_path=s["model_path"], start_pose=s["start_pose"], frame_start=start,
                    frame_end=end, foot_locking=s["foot_locking"])

    def _target(self, context):
        if self.properties.is_property_set("target"):
            return self.target
        target = context.scene.poise_target.armature
        return target.name if target is not None else ""

    def execute(self, context):
        return _run(self, target_bake.bake, context, target=self._target(context),
                    **self._arguments(context))

    # From the UI: generate on a worker thread (the native generator runs
    # without the GIL), poll it on a timer, Esc sets the cancel flag.
    def invoke(self, context, _event):
        if context.window is None:
            return self.execute(context)

        def report(level, message):
            self.report({level}, message)
        try:
            self._job = core.prepare_bake(context, report=report, **self._arguments(context))
            self._plan = target_bake.prepare(context, self._target(context), self._job, report)
        except core.PoiseError as e:
            self.report({'ERROR'}, str(e))
            return {'CANCELLED'}
        self._cancel, self._error = False, None
        self._thread = threading.Thread(target=self._generate, daemon=True)
        wm = context.window_manager
        wm.progress_begin(0, self._job.count30)
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        self._thread.start()
        POISE_OT_bake.running += 1
        return {'RUNNING_MODAL'}

    def _generate(self):
        try:
            self._job.generate(cancelled=lambda: self._cancel)
        except core.PoiseError as e:
            self._error = e

    def modal(self, context, event):
        if event.type == 'ESC' and event.value == 'PRESS':
            self._cancel = True
        if event.type != 'TIMER' and not self._cancel:
            return {'PASS_THROUGH'}
        wm = context.window_manager
        wm.progress_update(self._job.done)
        context.workspace.status_text_set(
            "Poise: baking, %d of %d frames at 30 fps (Esc cancels)"
            % (self._job.done, self._job.count30))
        if self._thread.is_alive():
            return {'RUNNING_MODAL'}
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        context.workspace.status_text_set(None)
        POISE_OT_bake.running -= 1
        if self._error is not None:
            self.report({'WARNING'} if isinstance(self._error, core.BakeCancelled)
                        else {'ERROR'}, str(self._error))
            return {'CANCELLED'}

        def report(level, message):
            self.report({level}, message)
        try:
            target_bake.finish(context, self._job, self._plan, report=report)
        except core.PoiseError as e:
            self.report({'ERROR'}, str(e))
            return {'CANCELLED'}
        except ReferenceError:
            self.report({'ERROR'}, "The rig or its COM empty was deleted during the bake; "
                        "nothing was written")
            return {'CANCELLED'}
        return {'FINISHED'}


class POISE_OT_extract_com(bpy.types.Operator):
    """Key the COM empty from the armature's action (edit the path, then re-bake)"""
    bl_idname = "poise.extract_com"
    bl_label = "Extract COM"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        if not _object_mode(cls, context):
            return False
        obj = context.active_object
        if obj is None or obj.type != 'ARMATURE':
            cls.poll_message_set("Select a Poise armature with an action")
            return False
        return True

    add_model_rig: BoolProperty(
        name="Add a rig of the model's body", default=True,
        description="When this armature's proportions are not the model's (an imported BVH), "
        "also add a Poise rig that follows the extracted COM: baking it puts the motion on the "
        "body the model animates")

    def execute(self, context):
        return _run(self, core.extract_com, context, add_model_rig=self.add_model_rig,
                    model_path=context.scene.poise.model_path)


class POISE_OT_import_bvh(bpy.types.Operator, ImportHelper):
    """Import a BVH onto the Poise rig (retargeted, 30 fps) as an armature with an action"""
    bl_idname = "poise.import_bvh"
    bl_label = "Import BVH (Poise)"
    bl_options = {'REGISTER', 'UNDO'}

    filename_ext = ".bvh"
    filter_glob: StringProperty(default="*.bvh", options={'HIDDEN'})
    source_units: EnumProperty(
        name="Units",
        items=(('AUTO', "Detect", "Judge the unit from the skeleton's leg length"),
               ('m', "Metres", ""), ('cm', "Centimetres", ""), ('mm', "Millimetres", ""),
               ('in', "Inches", ""),
               ('cmu', "CMU units", "The CMU database's own unit, 1/0.45 inch (5.64 cm)")),
        default='AUTO')
    map_path: StringProperty(name="Joint map", subtype='FILE_PATH',
                             description="Optional JSON joint map; empty: detect")
    update_scene_range: BoolProperty(name="Update scene range", default=True)
    on_floor: BoolProperty(name="Put on the floor", default=True,
                           description="Move the clip up or down so its feet stand on z = 0 "
                           "(off: the height the file's skeleton puts them at)")

    @classmethod
    def poll(cls, context):
        return _object_mode(cls, context)

    def execute(self, context):
        return _run(self, core.import_bvh, context, self.filepath,
                    source_units=self.source_units, map_path=self.map_path,
                    update_scene_range=self.update_scene_range, on_floor=self.on_floor)


class POISE_OT_retry_native(bpy.types.Operator):
    """Try loading the Poise native module again (after rebuilding or reinstalling it)"""
    bl_idname = "poise.retry_native"
    bl_label = "Retry Loading"

    def execute(self, context):
        from . import native
        native.retry()
        ok, message = native.status()
        self.report({'INFO'} if ok else {'ERROR'}, message)
        return {'FINISHED'} if ok else {'CANCELLED'}


def _menu_import(self, _context):
    self.layout.operator(POISE_OT_import_bvh.bl_idname, text="Motion Capture via Poise (.bvh)")


_CLASSES = (POISE_OT_add_com_rig, POISE_OT_bake, POISE_OT_extract_com, POISE_OT_import_bvh,
            POISE_OT_retry_native)


@bpy.app.handlers.persistent
def _forget_running_bakes(_scene):
    # Loading a file drops modal handlers without a last call: a bake that
    # was running must not block the next one forever.
    POISE_OT_bake.running = 0


def register():
    for cls in _CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.TOPBAR_MT_file_import.append(_menu_import)
    bpy.app.handlers.load_pre.append(_forget_running_bakes)


def unregister():
    if _forget_running_bakes in bpy.app.handlers.load_pre:
        bpy.app.handlers.load_pre.remove(_forget_running_bakes)
    bpy.types.TOPBAR_MT_file_import.remove(_menu_import)
    for cls in reversed(_CLASSES):
        bpy.utils.unregister_class(cls)
