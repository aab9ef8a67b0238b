#!/usr/bin/env python3
"""Writes native/paths/suite.json: the animator-style COM path suite.

Every path starts from standing (1 s still), is keyed every 0.25 s, and its
speed eases in and out the way an animator's ease curves do (no step sway:
a keyed path has none). Positions are metres on the floor, Blender's Z-up
world; dz is the COM height offset from standing; headings are degrees,
0 facing -Y as the rig rests, 90 facing +X.

    python3 scripts/make_path_suite.py            # rewrites the suite
"""
import json
import math
import os

KEY_STEP = 0.25  # s between keys
STILL = 1.0      # s standing at the start and the end


def smoothstep(u):
    u = min(1.0, max(0.0, u))
    return u * u * (3 - 2 * u)


def speed_profile(segments):
    """segments: [(duration_s, speed_from, speed_to)] -> speed(t), total."""
    def speed(t):
        start = 0.0
        for duration, a, b in segments:
            if t < start + duration:
                return a + (b - a) * smoothstep((t - start) / duration)
            start += duration
        return segments[-1][2]
    return speed, sum(d for d, _, _ in segments)


def distance_keys(segments, step=1.0 / 120):
    """Arc length travelled at each key time (integrated finely)."""
    speed, total = speed_profile(segments)
    keys, s, t, next_key = [], 0.0, 0.0, 0.0
    while t <= total + 1e-9:
        if t >= next_key - 1e-9:
            keys.append((round(next_key, 4), s))
            next_key += KEY_STEP
        s += speed(t + step / 2) * step
        t += step
    if keys[-1][0] < total - 1e-9:
        keys.append((round(total, 4), s))
    return keys


def walk_segments(speed, cruise, accel, decel=None):
    decel = accel if decel is None else decel
    return [(STILL, 0, 0), (accel, 0, speed), (cruise, speed, speed), (decel, speed, 0),
            (STILL + 0.5, 0, 0)]


def straight(name, kind, speed, cruise, accel, direction=(0.0, -1.0), dz=0.0,
             heading=None, description=""):
    keys = []
    for t, s in distance_keys(walk_segments(speed, cruise, accel)):
        key = [t, round(direction[0] * s, 5), round(direction[1] * s, 5), dz]
        if heading is not None:
            key.append(heading)
        keys.append(key)
    path = {"name": name, "kind": kind, "description": description, "keys": keys}
    if heading is not None:
        path["facing"] = True
    return path


def circle(name, radius, speed, cruise, face_point=False, description=""):
    keys = []
    for t, s in distance_keys(walk_segments(speed, cruise, 1.0)):
        a = s / radius  # counter-clockwise from (radius, 0), centre at the origin
        x, y = radius * math.cos(a), radius * math.sin(a)
        key = [t, round(x, 5), round(y, 5), 0.0]
        if face_point:
            # Facing the centre: the direction (-x, -y) as a heading.
            key.append(round(math.degrees(math.atan2(-x, y)), 3))
        keys.append(key)
    # Unwrap headings so the interpolation never spins the wrong way.
    if face_point:
        for i in range(1, len(keys)):
            while keys[i][4] - keys[i - 1][4] > 180:
                keys[i][4] -= 360
            while keys[i][4] - keys[i - 1][4] < -180:
                keys[i][4] += 360
    path = {"name": name, "kind": "walk", "description": description, "keys": keys}
    if face_point:
        path["facing"] = True
    return path


def crouch_walk():
    # Stand, lower 25 cm over 1 s, walk 0.8 m/s for 6 s, stop, rise.
    segments = walk_segments(0.8, 6.0, 1.0)
    keys = []
    total = sum(d for d, _, _ in segments)
    for t, s in distance_keys(segments):
        down = smoothstep(t / 1.0) - smoothstep((t - (total - 1.25)) / 1.0)
        keys.append([t, 0.0, round(-s, 5), round(-0.25 * down, 5)])
    return {"name": "crouch_walk_0.8", "kind": "crouch",
            "description": "lower the COM 25 cm, walk 6 s at 0.8 m/s, stop, rise",
            "keys": keys}


def stop_and_go():
    segments = [(STILL, 0, 0)]
    for _ in range(3):
        segments += [(0.8, 0, 1.2), (2.2, 1.2, 1.2), (0.8, 1.2, 0), (1.2, 0, 0)]
    segments.append((STILL, 0, 0))
    keys = [[t, 0.0, round(-s, 5), 0.0] for t, s in distance_keys(segments)]
    return {"name": "stop_and_go", "kind": "walk",
            "description": "walk 3 s at 1.2 m/s, stand 2 s, three times", "keys": keys}


def stand():
    keys = [[round(k * KEY_STEP, 4), 0.0, 0.0, 0.0] for k in range(int(10 / KEY_STEP) + 1)]
    return {"name": "stand_10s", "kind": "stand", "description": "10 s of standing still",
            "keys": keys}


def turn_on_spot():
    keys = []
    for k in range(int(6 / KEY_STEP) + 1):
        t = k * KEY_STEP
        keys.append([t, 0.0, 0.0, 0.0, round(180 * smoothstep((t - 1.5) / 1.5), 3)])
    return {"name": "turn_180_on_spot", "kind": "turn", "facing": True,
            "description": "turn 180 degrees on the spot over 1.5 s", "keys": keys}


def main():
    paths = [
        straight("walk_0.8", "walk", 0.8, 6.0, 1.0, description="straight walk at 0.8 m/s, stop"),
        straight("walk_1.2", "walk", 1.2, 6.0, 1.0, description="straight walk at 1.2 m/s, stop"),
        straight("walk_1.6", "walk", 1.6, 6.0, 1.2, description="straight walk at 1.6 m/s, stop"),
        straight("run_2.5", "run", 2.5, 5.0, 1.5, description="straight run at 2.5 m/s, stop"),
        straight("run_3.5", "run", 3.5, 5.0, 2.0, description="straight run at 3.5 m/s, stop"),
        circle("circle_r2_1.2", 2.0, 1.2, 10.0, description="circle of 2 m radius at 1.2 m/s"),
        circle("circle_r5_1.2", 5.0, 1.2, 12.0, description="circle of 5 m radius at 1.2 m/s"),
        crouch_walk(),
        stop_and_go(),
        stand(),
        # Facing given (issue: face where the animator says).
        # The character faces -Y at rest with its left side towards +X.
        straight("sidestep_right_0.8", "walk", 0.8, 4.0, 1.0, direction=(-1.0, 0.0), heading=0.0,
                 description="sidestep to the right at 0.8 m/s: facing -Y, moving -X"),
        straight("sidestep_left_0.8", "walk", 0.8, 4.0, 1.0, direction=(1.0, 0.0), heading=0.0,
                 description="sidestep to the left at 0.8 m/s: facing -Y, moving +X"),
        straight("backward_0.8", "walk", 0.8, 4.0, 1.0, direction=(0.0, 1.0), heading=0.0,
                 description="walk backwards at 0.8 m/s: facing -Y, moving +Y"),
        turn_on_spot(),
        circle("circle_facing_centre", 2.0, 1.0, 10.0, face_point=True,
               description="circle of 2 m radius at 1.0 m/s, facing its centre"),
    ]
    out = os.path.join(os.path.dirname(__file__), "..", "native", "paths", "suite.json")
    with open(out, "w") as f:
        f.write('{"paths": [\n')
        for i, p in enumerate(paths):
            keys = p.pop("keys")
            head = json.dumps(p)[:-1]
            f.write(head + ', "keys": [\n')
            f.write(",\n".join("  " + json.dumps(k) for k in keys))
            f.write("\n]}" + (",\n" if i + 1 < len(paths) else "\n"))
        f.write("]}\n")
    print("wrote", os.path.normpath(out), len(paths), "paths")


if __name__ == "__main__":
    main()
