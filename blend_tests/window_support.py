"""What the windowed tests (window_*.py, under xvfb-run with
--enable-event-simulate) share: failing from inside a timer, the 3D view's
context, pressing Esc,
starting the test once the window is up, and the state of an armature that
a cancelled bake must leave as it was.

Failures inside timers do not reach Blender's exit code, so fail() and the
tests' own success paths end the process with os._exit."""

import os

import bpy

import poise_test_support as support


def fail(message):
    print("FAIL: %s" % message, flush=True)
    os._exit(1)


def view3d_override():
    """A context override for the first window's 3D view (what the panel's
    buttons run in)."""
    win = bpy.context.window_manager.windows[0]
    area = next(a for a in win.screen.areas if a.type == 'VIEW_3D')
    return bpy.context.temp_override(window=win, area=area)


def press_esc():
    """Esc pressed and released in the first window."""
    win = bpy.context.window_manager.windows[0]
    win.event_simulate(type='ESC', value='PRESS')
    win.event_simulate(type='ESC', value='RELEASE')


def armature_state(obj):
    """(its action's name or None, {pose bone: matrix_basis as a tuple})."""
    anim = obj.animation_data
    return (anim.action.name if anim and anim.action else None,
            {pb.name: tuple(v for row in pb.matrix_basis for v in row) for pb in obj.pose.bones})


def start(first_step, timeout_s, extra_args=None):
    """Parses the test's arguments, enables the add-on (native module and
    model required), runs first_step once the window is up and fails the
    test after timeout_s. Returns the parsed arguments."""
    args = support.parse_args(extra_args)
    support.enable_addon(args)
    support.require_native(args)
    support.require_model(args)
    bpy.app.timers.register(first_step, first_interval=1.0)
    bpy.app.timers.register(lambda: fail("timed out after %g s" % timeout_s),
                            first_interval=timeout_s)
    return args
