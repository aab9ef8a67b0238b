"""Benchmark (not a test): the same scene baked again and again, as an
animator tweaks and re-bakes (issue 18 saw 0.5 to 3.5 s for repeat bakes of
a 240-frame 24 fps scene whose first bake took 0.48 s).

    blender -b --factory-startup --python blend_tests/bench_repeat_bake.py -- \\
        [--fps 24] [--runs 10]

Prints each bake's own clock (armature.poise.bake_seconds) and wall time,
then the first bake against the median of the repeats. Every bake keeps the
previous action, so the file grows by one action a bake, as it does for a
user.
"""

import os
import statistics
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402

sys.path.insert(0, os.path.join(support.REPO, "scripts"))
import demo_scene  # noqa: E402


def main():
    def options(parser):
        parser.add_argument("--fps", type=int, default=24)
        parser.add_argument("--runs", type=int, default=10)
    args = support.parse_args(options)
    support.enable_addon(args)
    support.require_native(args)
    support.require_model(args)
    context = bpy.context
    armature, empty = demo_scene.build(context, fps=args.fps, duration=10.0,
                                       model_path=args.model)
    scene = context.scene
    frames = scene.frame_end - scene.frame_start + 1
    walls, bakes = [], []
    for run in range(args.runs):
        context.view_layer.objects.active = empty
        t0 = time.perf_counter()
        result = bpy.ops.poise.bake(model_path=args.model)
        walls.append(time.perf_counter() - t0)
        support.check(result == {'FINISHED'}, "bake returned %r" % result)
        bakes.append(armature.poise.bake_seconds)
        print("BENCH repeat bake %d of %d scene frames at %d fps: %.3f s in bake, %.3f s wall; "
              "%d actions in the file" % (run + 1, frames, args.fps, bakes[-1], walls[-1],
                                          len(bpy.data.actions)), flush=True)
    repeats = bakes[1:] or bakes
    print("BENCH repeat bakes, %d scene frames at %d fps: first %.3f s in bake (%.3f wall); "
          "repeats median %.3f s (%.3f wall), max %.3f s; median/first %.2f"
          % (frames, args.fps, bakes[0], walls[0], statistics.median(repeats),
             statistics.median(walls[1:] or walls), max(repeats),
             statistics.median(repeats) / bakes[0]))


main()
