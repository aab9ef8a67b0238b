"""The "Poise" tab of the 3D viewport's sidebar."""

import bpy

from . import native, scene_rig

# What a label holds at the sidebar's default width and UI scale without
# being cut (measured in a Blender 3.4 window: 27 characters cut).
LABEL_CHARS = 26


class POISE_PT_main(bpy.types.Panel):
    bl_label = "Poise"
    bl_idname = "POISE_PT_main"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Poise"

    def draw(self, context):
        layout = self.layout
        ok, message = native.status()
        if not ok:
            box = layout.box()
            box.alert = True
            box.label(text="Native module unavailable", icon='ERROR')
            for line in _wrap(message, LABEL_CHARS):
                box.label(text=line)
            box.operator("poise.retry_native", icon='FILE_REFRESH')
        settings = context.scene.poise
        layout.operator("poise.add_com_rig", icon='ARMATURE_DATA')

        armature, empty = scene_rig.find_rig(context.active_object)
        col = layout.column(align=True)
        col.label(text="Rig: %s" % (armature.name if armature else "-"))
        col.label(text="COM empty: %s" % (empty.name if empty else "-"))

        box = layout.box()
        box.prop(settings, "model_path", text="Model")
        if not settings.model_path:
            box.label(text="Empty: the shipped model")
        box.prop(settings, "start_pose", text="Start")
        box.prop(settings, "use_scene_range")
        if not settings.use_scene_range:
            # One a line: in a row of two, "Start" is cut to "Star".
            col = box.column(align=True)
            col.prop(settings, "frame_start")
            col.prop(settings, "frame_end")
        # The operator takes the settings above from the scene (properties.BakeSettings).
        box.operator("poise.bake", icon='RENDER_ANIMATION')

        if armature is not None and armature.poise.has_bake:
            stats = armature.poise
            col = layout.column(align=True)
            col.label(text="Last bake:")
            col.label(text=stats.bake_action, icon='ACTION')
            col.label(text="%d frames in %.2f s" % (stats.bake_frames, stats.bake_seconds))
            col.label(text="COM off by %.1f cm, max %.1f"
                      % (stats.com_error_mean_cm, stats.com_error_max_cm))
            for line in stats.quality_lines.splitlines():
                col.label(text=line)
            if stats.quality_warning:
                col.label(text=stats.quality_warning, icon='ERROR')
            col.label(text="Facing: %s" % ("keyed" if stats.facing_keyed else "travel"))
            if stats.clamped_com_frames:
                col.label(text="%d frames clamped" % stats.clamped_com_frames, icon='ERROR')
            if stats.unreached_frames:
                col.label(text="Out of reach: %d frames"
                          % stats.unreached_frames, icon='ERROR')

        col = layout.column(align=True)
        col.operator("poise.extract_com", icon='EMPTY_AXIS')
        col.operator("poise.import_bvh", text="Import BVH", icon='IMPORT')


def _wrap(text, width):
    lines, line = [], ""
    for word in text.split():
        if line and len(line) + 1 + len(word) > width:
            lines.append(line)
            line = word
        else:
            line = "%s %s" % (line, word) if line else word
    if line:
        lines.append(line)
    return lines


def register():
    bpy.utils.register_class(POISE_PT_main)


def unregister():
    bpy.utils.unregister_class(POISE_PT_main)
