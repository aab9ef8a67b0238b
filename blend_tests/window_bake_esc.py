"""In a real Blender window (run under xvfb-run with --enable-event-simulate):
Bake from the UI runs modally, no second bake starts meanwhile, and Esc
pressed while it generates cancels it and leaves the scene unchanged; a second
bake, not interrupted, finishes, and Ctrl+Z (ed.undo) takes it back (the
armature's action and the scene's actions as before it), Shift+Ctrl+Z
(ed.redo) brings it again. Undo needs a window: a headless Blender and the
bpy module have no undo stack, so this is the one test of it.

    xvfb-run -a blender --factory-startup --enable-event-simulate \\
        --python blend_tests/window_bake_esc.py -- --model PATH --addon-dir addon

Exits 0 when both hold, 1 when not (os._exit: Blender's own exit code does not
see failures inside timers)."""

import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402
import window_support as window  # noqa: E402
from window_support import fail  # noqa: E402

sys.path.insert(0, os.path.join(support.REPO, "scripts"))
import demo_scene  # noqa: E402

STATE = {}


def invoke_bake(duration):
    with window.view3d_override():
        armature, empty = demo_scene.build(bpy.context, fps=30, duration=duration,
                                           model_path=STATE["model"])
        bpy.context.view_layer.objects.active = empty
        bpy.context.scene.poise.model_path = STATE["model"]
        STATE["armature"], STATE["actions"] = armature, set(bpy.data.actions.keys())
        anim = armature.animation_data
        STATE["action_before"] = anim.action.name if anim and anim.action else None
        result = bpy.ops.poise.bake('INVOKE_DEFAULT')
    if result != {'RUNNING_MODAL'}:
        fail("Bake from the UI returned %r, not RUNNING_MODAL" % result)
    STATE["t0"] = time.perf_counter()


def first_bake():
    invoke_bake(1000.0)  # 30,000 frames: several seconds of generation
    win = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=win):
        if bpy.ops.poise.bake.poll():
            fail("a second bake could start while one runs")
    bpy.app.timers.register(press_esc, first_interval=0.3)


def press_esc():
    window.press_esc()
    bpy.app.timers.register(check_cancelled, first_interval=0.5)


def check_cancelled():
    armature = STATE["armature"]
    if time.perf_counter() - STATE["t0"] < 6.0 and not armature.poise.has_bake:
        return 0.5  # let the worker notice and stop
    if armature.poise.has_bake:
        fail("Esc did not cancel: the bake of 30,000 frames finished")
    if set(bpy.data.actions.keys()) != STATE["actions"]:
        fail("the cancelled bake changed the actions")
    STATE["cancelled_after"] = time.perf_counter() - STATE["t0"]
    invoke_bake(4.0)
    bpy.app.timers.register(check_finished, first_interval=0.5)
    return None


def check_finished():
    armature = STATE["armature"]
    if not armature.poise.has_bake:
        if time.perf_counter() - STATE["t0"] > 60:
            fail("the uninterrupted bake did not finish in 60 s")
        return 0.25
    if armature.poise.bake_frames != 121:
        fail("the modal bake wrote %d frames, expected 121" % armature.poise.bake_frames)
    STATE["baked"] = (armature.name, armature.animation_data.action.name)
    bpy.app.timers.register(check_undo, first_interval=0.2)
    return None


def _action_of(name):
    armature = bpy.data.objects.get(name)  # undo reloads the data: look it up again
    anim = armature.animation_data if armature else None
    return anim.action.name if anim and anim.action else None


def check_undo():
    name, baked = STATE["baked"]
    win = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=win):
        result = bpy.ops.ed.undo()
    if result != {'FINISHED'}:
        fail("undo after the bake returned %r" % result)
    if _action_of(name) != STATE["action_before"] or baked in bpy.data.actions:
        fail("undo did not take the bake back: the armature's action is %r, the actions %s"
             % (_action_of(name), sorted(bpy.data.actions.keys())))
    with bpy.context.temp_override(window=win):
        result = bpy.ops.ed.redo()
    if result != {'FINISHED'} or _action_of(name) != baked:
        fail("redo did not bring the bake back (%r): the armature's action is %r"
             % (result, _action_of(name)))
    print("OK: Esc cancelled a modal bake, scene unchanged; an uninterrupted one wrote 121 "
          "frames; undo took it back and redo brought it again", flush=True)
    os._exit(0)


def main():
    STATE["model"] = window.start(first_bake, 120.0).model


main()
