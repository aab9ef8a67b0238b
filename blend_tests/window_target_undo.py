"""In a real Blender window (under xvfb-run with --enable-event-simulate), a
bake with a Target armature (issue 20): Esc while it generates leaves the
target untouched (its pose, its action, the scene's actions); an
uninterrupted bake puts an action on the target; Ctrl+Z (ed.undo) takes the
rig's and the target's back together, Shift+Ctrl+Z (ed.redo) brings both
again. Undo needs a window, so this is the test of it (Blender 3.4).

    xvfb-run -a blender --factory-startup --enable-event-simulate \\
        --python blend_tests/window_target_undo.py -- --model PATH --addon-dir addon

Exits 0 when all hold, 1 when not (os._exit, as window_bake_esc.py)."""

import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402
import window_support as window  # noqa: E402
from window_support import fail  # noqa: E402
import target_rigs  # noqa: E402

sys.path.insert(0, os.path.join(support.REPO, "scripts"))
import demo_scene  # noqa: E402

STATE = {}


def target_state():
    return window.armature_state(bpy.data.objects.get(STATE["target"]))


def invoke_bake(duration):
    with window.view3d_override():
        rig, empty = demo_scene.build(bpy.context, fps=30, duration=duration,
                                      model_path=STATE["model"])
        target = target_rigs.mixamo_apose(bpy.context, rig)
        bpy.context.scene.poise_target.armature = target
        bpy.context.view_layer.objects.active = empty
        bpy.context.scene.poise.model_path = STATE["model"]
        STATE["rig"], STATE["target"] = rig.name, target.name
        STATE["actions"] = set(bpy.data.actions.keys())
        STATE["before"] = target_state()
        bpy.ops.ed.undo_push(message="scene built")
        result = bpy.ops.poise.bake('INVOKE_DEFAULT')
    if result != {'RUNNING_MODAL'}:
        fail("Bake from the UI returned %r, not RUNNING_MODAL" % result)
    STATE["t0"] = time.perf_counter()


def first_bake():
    invoke_bake(1000.0)  # 30,000 frames: several seconds of generation
    bpy.app.timers.register(press_esc, first_interval=0.3)


def press_esc():
    window.press_esc()
    bpy.app.timers.register(check_cancelled, first_interval=0.5)


def check_cancelled():
    rig = bpy.data.objects[STATE["rig"]]
    if time.perf_counter() - STATE["t0"] < 6.0 and not rig.poise.has_bake:
        return 0.5
    if rig.poise.has_bake:
        fail("Esc did not cancel: the bake of 30,000 frames finished")
    if target_state() != STATE["before"]:
        fail("the cancelled bake changed the target")
    if set(bpy.data.actions.keys()) != STATE["actions"]:
        fail("the cancelled bake changed the actions")
    invoke_bake(3.0)
    bpy.app.timers.register(check_finished, first_interval=0.5)
    return None


def check_finished():
    rig = bpy.data.objects[STATE["rig"]]
    if not rig.poise.has_bake:
        if time.perf_counter() - STATE["t0"] > 60:
            fail("the uninterrupted bake did not finish in 60 s")
        return 0.25
    action, _ = target_state()
    if action is None or not action.startswith(STATE["target"] + ".poise_bake"):
        fail("the bake put no action on the target (it has %r)" % action)
    STATE["baked"] = (action, rig.animation_data.action.name)
    bpy.app.timers.register(check_undo, first_interval=0.2)
    return None


def check_undo():
    target_action, rig_action = STATE["baked"]
    win = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=win):
        result = bpy.ops.ed.undo()
    if result != {'FINISHED'}:
        fail("undo after the bake returned %r" % result)
    rig = bpy.data.objects[STATE["rig"]]
    rig_now = rig.animation_data.action.name if rig.animation_data and \
        rig.animation_data.action else None
    if target_state() != STATE["before"] or target_action in bpy.data.actions or \
            rig_now == rig_action:
        fail("undo did not take the bake back: the target has %r, the rig %r, the actions %s"
             % (target_state()[0], rig_now, sorted(bpy.data.actions.keys())))
    with bpy.context.temp_override(window=win):
        result = bpy.ops.ed.redo()
    if result != {'FINISHED'} or target_state()[0] != target_action:
        fail("redo did not bring the bake back (%r): the target has %r"
             % (result, target_state()[0]))
    print("OK: Esc left the target untouched; a bake onto it was undone and redone with the "
          "rig's", flush=True)
    os._exit(0)


def main():
    STATE["model"] = window.start(first_bake, 120.0).model


main()
