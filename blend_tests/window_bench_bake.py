"""The bake benchmark in a real Blender window (run under xvfb-run): the same
--frames-frame wander (bench_bake.py's path) baked through exec, as a script
calls bpy.ops.poise.bake(), and through the Bake button's modal path (the
worker thread, the timer, the status bar), alternately --runs times each.
Prints every run and the medians; fails when the modal median is more than
--bar times the exec median (issue 18: the button was 15-30x slower).

    xvfb-run -a -s "-screen 0 1024x700x24" blender --factory-startup \\
        --python blend_tests/window_bench_bake.py -- --model PATH --addon-dir addon \\
        [--frames 10000] [--runs 3] [--bar 1.5]

Both are timed the same way: the bake's own clock (armature.poise.bake_seconds,
from reading the scene to the action written; for the modal path that
includes the worker and the polling) and the wall time from the call to the
action being there. Exits through os._exit (failures inside timers do not
reach Blender's exit code)."""

import os
import statistics
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402
import window_support as window  # noqa: E402
from window_support import fail  # noqa: E402

sys.path.insert(0, os.path.join(support.REPO, "scripts"))
import demo_scene  # noqa: E402

STATE = {"runs": {"exec": [], "modal": []}, "walls": {"exec": [], "modal": []}}
# The viewport has not redrawn for this long: a run may start.
SETTLE_SECONDS = 1.0


def setup():
    frames = STATE["frames"]
    with window.view3d_override():
        armature, empty = demo_scene.build(bpy.context, fps=30, duration=(frames - 1) / 30.0,
                                           model_path=STATE["model"])
        demo_scene.key_wander(empty, bpy.context.scene.frame_start, frames)
        bpy.context.view_layer.objects.active = empty
    bpy.context.scene.poise.model_path = STATE["model"]
    STATE["armature"] = armature
    STATE["order"] = ["exec", "modal"] * STATE["count"]
    STATE["last_draw"] = STATE["settling"] = time.perf_counter()
    STATE["draws"] = 0
    STATE["handler"] = bpy.types.SpaceView3D.draw_handler_add(count_draw, (), 'WINDOW',
                                                              'POST_PIXEL')
    bpy.app.timers.register(next_run, first_interval=0.5)


def count_draw():
    STATE["last_draw"] = time.perf_counter()
    STATE["draws"] += 1


def next_run():
    if not STATE["order"]:
        return report()
    # The viewport redraws for a while after a bake (Workbench's anti-aliasing
    # accumulates its samples, each a full redraw: about 0.8 s of CPU each
    # with llvmpipe under Xvfb). Start each run once it has settled, so that
    # neither path pays for the previous one's redraws.
    quiet = time.perf_counter() - STATE["last_draw"]
    if quiet < SETTLE_SECONDS and time.perf_counter() - STATE["settling"] < 30.0:
        return 0.1
    kind = STATE["order"].pop(0)
    STATE["draws_at_start"] = STATE["draws"]
    STATE["kind"], STATE["before"] = kind, STATE["armature"].poise.bake_action
    STATE["t0"] = time.perf_counter()
    with window.view3d_override():
        if kind == "exec":
            result = bpy.ops.poise.bake('EXEC_DEFAULT')
        else:
            result = bpy.ops.poise.bake('INVOKE_DEFAULT')
    if result not in ({'FINISHED'}, {'RUNNING_MODAL'}):
        fail("%s bake returned %r" % (kind, result))
    bpy.app.timers.register(wait_for_bake, first_interval=0.005)
    return None


def wait_for_bake():
    stats = STATE["armature"].poise
    if stats.bake_action == STATE["before"]:
        if time.perf_counter() - STATE["t0"] > 300:
            fail("the %s bake did not finish in 300 s" % STATE["kind"])
        return 0.005
    wall = time.perf_counter() - STATE["t0"]
    kind = STATE["kind"]
    STATE["runs"][kind].append(stats.bake_seconds)
    STATE["walls"][kind].append(wall)
    print("BENCH %s bake of %d frames: %.2f s in bake, %.2f s wall (the viewport redrew %d "
          "times meanwhile)" % (kind, STATE["frames"], stats.bake_seconds, wall,
                                STATE["draws"] - STATE["draws_at_start"]), flush=True)
    STATE["settling"] = time.perf_counter()
    bpy.app.timers.register(next_run, first_interval=0.5)
    return None


def report():
    median = {k: statistics.median(v) for k, v in STATE["runs"].items()}
    walls = {k: statistics.median(v) for k, v in STATE["walls"].items()}
    ratio = median["modal"] / median["exec"]
    print("BENCH window, %d frames, medians of %d runs each: exec %.2f s, modal %.2f s in bake "
          "(%.2f x); wall exec %.2f s, modal %.2f s"
          % (STATE["frames"], STATE["count"], median["exec"], median["modal"], ratio,
             walls["exec"], walls["modal"]), flush=True)
    if ratio > STATE["bar"]:
        fail("the Bake button (modal) takes %.2f x the exec bake's time; the bar is %.1f x"
             % (ratio, STATE["bar"]))
    print("OK: the modal bake is within %.1f x of exec" % STATE["bar"], flush=True)
    os._exit(0)


def main():
    def options(parser):
        parser.add_argument("--frames", type=int, default=10000)
        parser.add_argument("--runs", type=int, default=3)
        parser.add_argument("--bar", type=float, default=1.5)
    args = window.start(setup, 900.0, options)
    STATE.update(model=args.model, frames=args.frames, count=args.runs, bar=args.bar)


main()
