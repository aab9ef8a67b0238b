#!/usr/bin/python3
"""Facing error of generated motion against a capture, frame by frame.

    scripts/heading_error.py TRUTH.bvh GENERATED.bvh [EVERY]

Both files are rig BVHs as `poise retarget` and `poise generate` write them
(Y up, the Hips channels Xposition Yposition Zposition Zrotation Xrotation
Yrotation). The heading is the direction of the Hips' +Z axis on the floor;
the error is the generated heading minus the true one, wrapped to -180..180
degrees. Prints every EVERY-th frame (default 120) and the percentiles of the
absolute error over all frames.
"""

import math
import sys


def hips_channels(path):
    with open(path) as f:
        lines = f.read().split("\n")
    start = lines.index("MOTION") + 3
    return [[float(v) for v in line.split()[:6]] for line in lines[start:] if line.strip()]


def rotation(axis, degrees):
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    if axis == "X":
        return [[1, 0, 0], [0, c, -s], [0, s, c]]
    if axis == "Y":
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def multiply(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def heading(channels):
    m = multiply(multiply(rotation("Z", channels[3]), rotation("X", channels[4])),
                 rotation("Y", channels[5]))
    return math.degrees(math.atan2(m[0][2], m[2][2]))  # +Z axis, on the X-Z floor


def main():
    truth, generated = hips_channels(sys.argv[1]), hips_channels(sys.argv[2])
    every = int(sys.argv[3]) if len(sys.argv) > 3 else 120
    errors = []
    for f in range(min(len(truth), len(generated))):
        e = (heading(generated[f]) - heading(truth[f]) + 180) % 360 - 180
        errors.append(e)
        if f % every == 0:
            print("frame %5d  heading error %7.1f deg" % (f, e))
    magnitudes = sorted(abs(e) for e in errors)
    print("|heading error| over %d frames: %s" % (len(magnitudes), ", ".join(
        "p%d %.0f deg" % (p, magnitudes[min(len(magnitudes) - 1, len(magnitudes) * p // 100)])
        for p in (10, 25, 50, 75, 90))))


if __name__ == "__main__":
    main()
