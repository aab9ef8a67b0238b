"""Benchmark (not a test): bake 3000 frames (100 s at 30 fps) and print the time.

    blender -b --factory-startup --python blend_tests/bench_bake.py -- [--model PATH]
"""

import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402

sys.path.insert(0, os.path.join(support.REPO, "scripts"))
import demo_scene  # noqa: E402

FRAMES = 3000


def main():
    args = support.parse_args()
    support.enable_addon(args)
    support.require_native(args)
    support.require_model(args)
    context = bpy.context
    armature, empty = demo_scene.build(context, fps=30, duration=(FRAMES - 1) / 30.0,
                                       model_path=args.model)
    scene = context.scene
    support.check(scene.frame_end - scene.frame_start + 1 == FRAMES, "scene has %d frames"
                  % (scene.frame_end - scene.frame_start + 1))
    context.view_layer.objects.active = empty
    t0 = time.perf_counter()
    result = bpy.ops.poise.bake(model_path=args.model)
    wall = time.perf_counter() - t0
    support.check(result == {'FINISHED'}, "bake returned %r" % result)
    stats = armature.poise
    print("BENCH bake %d frames: %.2f s wall (operator incl. undo push), %.2f s in bake, "
          "%.2f ms/frame; COM error mean %.2f cm, max %.2f cm; foot skating %.1f cm/s"
          % (FRAMES, wall, stats.bake_seconds, 1000 * stats.bake_seconds / FRAMES,
             stats.com_error_mean_cm, stats.com_error_max_cm, stats.foot_skate_cm_s))


main()
