"""A screenshot of a bake in progress in a real Blender window: the panel and
the status bar's "Poise: baking, N of M scene frames (Esc cancels)" (written
once the bake has run 2 s: operators.STATUS_SECONDS); then Esc.

    blender -b --factory-startup --python-expr \\
        "import bpy; bpy.ops.wm.save_as_mainfile(filepath='/tmp/empty.blend')"
    xvfb-run -a -s "-screen 0 1280x720x24" blender /tmp/empty.blend --enable-event-simulate \\
        --python scripts/shot_bake_progress.py -- docs/bake_progress.png

(Opening a file skips the splash screen.)"""

import os
import sys

import bpy

REPO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, os.path.join(REPO, "addon"))
sys.path.insert(0, os.path.join(REPO, "scripts"))
import demo_scene  # noqa: E402
import poise  # noqa: E402

OUT = sys.argv[sys.argv.index("--") + 1] if "--" in sys.argv else "bake_progress.png"


def start():
    poise.register()
    from poise import panels
    # The sidebar opens on its Item tab: show the panel there for the picture.
    bpy.utils.unregister_class(panels.POISE_PT_main)
    panels.POISE_PT_main.bl_category = "Item"
    bpy.utils.register_class(panels.POISE_PT_main)
    win = bpy.context.window_manager.windows[0]
    area = next(a for a in win.screen.areas if a.type == 'VIEW_3D')
    with bpy.context.temp_override(window=win, area=area):
        area.spaces[0].show_region_ui = True
        _, empty = demo_scene.build(bpy.context, fps=30, duration=1500.0)
        bpy.context.view_layer.objects.active = empty
        bpy.ops.poise.bake('INVOKE_DEFAULT')
    bpy.app.timers.register(shot, first_interval=3.0)


def shot():
    win = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=win):
        bpy.ops.screen.screenshot(filepath=os.path.abspath(OUT))
    print("wrote %s" % OUT, flush=True)
    win.event_simulate(type='ESC', value='PRESS')
    bpy.app.timers.register(lambda: os._exit(0), first_interval=2.0)


bpy.app.timers.register(start, first_interval=1.0)
