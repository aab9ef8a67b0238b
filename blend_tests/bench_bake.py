"""Benchmark (not a test): a full headless bake, generation plus writing the
action, of a keyed path of --frames frames at 30 fps (default 3000), and the
time, the time per frame and the peak memory of the Blender process.

    blender -b --factory-startup --python blend_tests/bench_bake.py -- --frames 10000

Issue 11's bar: a 10,000-frame bake in at most 1.5 s (the "in bake" figure:
the operator's own timing of generation and writing; the wall time adds
Blender's undo push).
"""

import os
import resource
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402

sys.path.insert(0, os.path.join(support.REPO, "scripts"))
import demo_scene  # noqa: E402


def main():
    def frames_option(parser):
        parser.add_argument("--frames", type=int, default=3000)
    args = support.parse_args(frames_option)
    frames = args.frames
    support.enable_addon(args)
    support.require_native(args)
    support.require_model(args)
    context = bpy.context
    armature, empty = demo_scene.build(context, fps=30, duration=(frames - 1) / 30.0,
                                       model_path=args.model)
    demo_scene.key_wander(empty, context.scene.frame_start, frames)
    scene = context.scene
    support.check(scene.frame_end - scene.frame_start + 1 == frames, "scene has %d frames"
                  % (scene.frame_end - scene.frame_start + 1))
    context.view_layer.objects.active = empty
    t0 = time.perf_counter()
    result = bpy.ops.poise.bake(model_path=args.model)
    wall = time.perf_counter() - t0
    support.check(result == {'FINISHED'}, "bake returned %r" % result)
    stats = armature.poise
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print("BENCH bake %d frames: %.2f s wall (operator incl. undo push), %.2f s in bake, "
          "%.3f ms/frame; COM error mean %.2f cm, max %.2f cm; foot skating %.1f cm/s; "
          "Blender peak memory %.0f MB"
          % (frames, wall, stats.bake_seconds, 1000 * stats.bake_seconds / frames,
             stats.com_error_mean_cm, stats.com_error_max_cm, stats.foot_skate_cm_s, peak_mb))


main()
