#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the benchmark suite of DESIGN section 9 into this folder (issue 10): 11 objects x 16
poses (8 standing, 8 lying) and 5 pairs x 16 configurations (8 apart, 8 touching), 256 scene
files named <object>-standing-<k>.json, <object>-lying-<k>.json, <a>+<b>-apart-<k>.json and
<a>+<b>-touching-<k>.json, categories single/standing, single/lying, double/apart,
double/touching. Standard library only, fixed seed: running it again rewrites the same bytes.

Physically at rest: a standing object stands on its base; a lying box on a face (roll +-90
degrees); a lying solid of revolution on the generator line of its profile's convex hull that
lies under its centre of mass (so a cup or tub lies tilted by its taper, a bottle on its body);
pairs stand apart (8-14 cm gap) or touching (0.2 mm gap, footprints exact for boxes and by the
largest radius for round objects, so nothing starts interpenetrating).

Usage: python3 make_bench.py [--out DIR]   (default: this folder)"""
import argparse
import json
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
OBJECTS_DIR = os.path.join(HERE, "..", "objects")
SINGLES = ["bottle", "can", "carton", "cereal_box", "cracker_box", "cup", "plain_box", "saltbox",
           "spice_jar", "tea_box", "tub"]
PAIRS = [("saltbox", "tea_box"), ("can", "tea_box"), ("bottle", "cereal_box"), ("cup", "spice_jar"),
         ("plain_box", "tub")]
TOUCH_GAP = 0.0002  # m
CIRCLE_SEGMENTS = 128


def load_model(name):
    with open(os.path.join(OBJECTS_DIR, name + ".json")) as f:
        return json.load(f)


def profile_of(model):
    """(r, z) profile bottom to top for round shapes, None for boxes and meshes."""
    shape = model["shape"]
    if "cylinder" in shape:
        r, h = shape["cylinder"]["radius"], shape["cylinder"]["height"]
        return [(0.0, -h / 2), (r, -h / 2), (r, h / 2), (0.0, h / 2)]
    if "revolution" in shape:
        return [tuple(p) for p in shape["revolution"]["profile"]]
    return None


def height_of(model):
    shape = model["shape"]
    if "box" in shape:
        return shape["box"][2]
    if "mesh" in shape:
        return 0.2  # carton.obj: 200 mm
    prof = profile_of(model)
    return prof[-1][1] - prof[0][1]


def footprint(model, yaw_deg, centre):
    """Standing footprint polygon (counter-clockwise) in the world xy plane."""
    shape = model["shape"]
    if "box" in shape:
        hx, hy = shape["box"][0] / 2, shape["box"][1] / 2
        pts = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
    elif "mesh" in shape:
        pts = [(-0.035, -0.035), (0.035, -0.035), (0.035, 0.035), (-0.035, 0.035)]
    else:
        r = max(p[0] for p in profile_of(model)) / math.cos(math.pi / CIRCLE_SEGMENTS)
        pts = [(r * math.cos(2 * math.pi * i / CIRCLE_SEGMENTS),
                r * math.sin(2 * math.pi * i / CIRCLE_SEGMENTS)) for i in range(CIRCLE_SEGMENTS)]
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    return [(centre[0] + c * x - s * y, centre[1] + s * x + c * y) for x, y in pts]


def polygons_overlap(a, b):
    """Separating-axis test for convex polygons."""
    for poly in (a, b):
        for i in range(len(poly)):
            x0, y0 = poly[i]
            x1, y1 = poly[(i + 1) % len(poly)]
            nx, ny = y1 - y0, x0 - x1
            pa = [nx * x + ny * y for x, y in a]
            pb = [nx * x + ny * y for x, y in b]
            if max(pa) < min(pb) or max(pb) < min(pa):
                return False
    return True


def touch_distance(ma, ya, mb, yb, direction):
    """Centre distance along `direction` at which the two standing footprints just touch."""
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = (lo + hi) / 2
        b = footprint(mb, yb, (direction[0] * mid, direction[1] * mid))
        if polygons_overlap(footprint(ma, ya, (0.0, 0.0)), b):
            lo = mid
        else:
            hi = mid
    return hi


def lying_tilt_deg(profile):
    """Tilt of the axis from horizontal when the solid lies on its side at rest (degrees;
    positive: the top end (larger z) raised)."""
    # Centre of mass of the uniform solid (frustum slices).
    vol = mz = 0.0
    for (r0, z0), (r1, z1) in zip(profile, profile[1:]):
        dz = z1 - z0
        if dz <= 0:
            continue
        v = math.pi * dz * (r0 * r0 + r0 * r1 + r1 * r1) / 3
        zc = z0 + dz * (r0 * r0 + 2 * r0 * r1 + 3 * r1 * r1) / (4 * (r0 * r0 + r0 * r1 + r1 * r1))
        vol += v
        mz += v * zc
    z_com = mz / vol
    # Upper convex hull of the outer points in (z, r): the lines the solid can lie on.
    pts = sorted({(z, r) for r, z in profile if r > 0})
    hull = []
    for p in pts:
        while len(hull) >= 2:
            (z0, r0), (z1, r1) = hull[-2], hull[-1]
            if (z1 - z0) * (p[1] - r0) - (r1 - r0) * (p[0] - z0) >= 0:
                hull.pop()
            else:
                break
        hull.append(p)
    for (z0, r0), (z1, r1) in zip(hull, hull[1:]):
        # The COM (z_com, 0) projected perpendicularly onto the edge's line.
        dz, dr = z1 - z0, r1 - r0
        t = ((z_com - z0) * dz + (0 - r0) * dr) / (dz * dz + dr * dr)
        if 0 <= t <= 1:
            return math.degrees(math.atan2(dr, dz))
    raise ValueError("no resting line")


def camera(look_at, scale):
    ox, oy, oz = 0.0, -0.46 * scale, 0.45 * scale
    return {"width": 1280, "height": 960, "fx": 1100, "fy": 1100, "cx": 640, "cy": 480,
            "baseline": 0.12,
            "position": [round(look_at[0] + ox, 5), round(look_at[1] + oy, 5),
                         round(look_at[2] + oz, 5)],
            "look_at": [round(v, 5) for v in look_at], "noise": {"sigma": 1.5}}


def scene(name, category, seed, objects, look_at, scale):
    return {"format": "ecvgrasp-scene/1", "name": name, "category": category, "seed": seed,
            "camera": camera(look_at, scale),
            "lights": [{"type": "point", "position": [round(look_at[0] + 0.35, 5),
                                                      round(look_at[1] - 0.45, 5), 1.2],
                        "intensity": 1.6, "radius": 0.03}],
            "ambient": 0.25,
            "table": {"size": [1.2, 0.8], "texture": {"kind": "wood", "seed": 1 + seed % 7,
                                                      "plank_width": 0.2}},
            "objects": objects}


def scale_for(height):
    return 1.0 + max(0.0, height - 0.14) * 1.5


def singles(rng):
    out = []
    seed = 1000
    for name in SINGLES:
        model = load_model(name)
        prof = profile_of(model)
        h = height_of(model)
        for lying in (False, True):
            for k in range(8):
                seed += 1
                yaw = round(k * 45 + rng.uniform(-15, 15), 2)
                x, y = round(rng.uniform(-0.03, 0.03), 4), round(rng.uniform(-0.02, 0.02), 4)
                if not lying:
                    rpy = [0, 0, yaw]
                    top = h
                elif prof is None:  # boxes and the carton: on a large side face, either one
                    rpy = [90 if k % 2 == 0 else -90, 0, yaw]
                    top = model["shape"]["box"][1] if "box" in model["shape"] else 0.07
                else:  # round: on the resting line, tilted by the taper
                    rpy = [round(90 - lying_tilt_deg(prof), 3), 0, yaw]
                    top = 2 * max(p[0] for p in prof)
                pose = "lying" if lying else "standing"
                obj = {"model": "../objects/%s.json" % name, "position": [x, y], "rpy_deg": rpy}
                look = (x, y, round(min(top, 0.2) / 2, 4))
                out.append(scene("%s-%s-%d" % (name, pose, k), "single/" + pose, seed, [obj], look,
                                 scale_for(top)))
    return out


def doubles(rng):
    out = []
    seed = 2000
    for a, b in PAIRS:
        ma, mb = load_model(a), load_model(b)
        h = max(height_of(ma), height_of(mb))
        for touching in (False, True):
            for k in range(8):
                seed += 1
                ya, yb = round(rng.uniform(0, 90), 2), round(rng.uniform(0, 90), 2)
                phi = math.radians(rng.uniform(-25, 25) + (180 if k % 2 else 0))
                d = (math.cos(phi), math.sin(phi))
                dist = touch_distance(ma, ya, mb, yb, d) + (
                    TOUCH_GAP if touching else rng.uniform(0.08, 0.14))
                cx, cy = rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02)
                pa = (cx - d[0] * dist / 2, cy - d[1] * dist / 2)
                pb = (cx + d[0] * dist / 2, cy + d[1] * dist / 2)
                objs = [{"model": "../objects/%s.json" % a,
                         "position": [round(pa[0], 5), round(pa[1], 5)], "rpy_deg": [0, 0, ya]},
                        {"model": "../objects/%s.json" % b,
                         "position": [round(pb[0], 5), round(pb[1], 5)], "rpy_deg": [0, 0, yb]}]
                # Rounding the positions must not close the gap.
                fa = footprint(ma, ya, tuple(objs[0]["position"]))
                fb = footprint(mb, yb, tuple(objs[1]["position"]))
                assert not polygons_overlap(fa, fb), (a, b, k)
                rel = "touching" if touching else "apart"
                look = (round(cx, 4), round(cy, 4), round(min(h, 0.2) / 2, 4))
                out.append(scene("%s+%s-%s-%d" % (a, b, rel, k), "double/" + rel, seed, objs, look,
                                 scale_for(h) * (1.0 + 0.5 * (dist > 0.2))))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=HERE)
    args = ap.parse_args()
    rng = random.Random(20261216)
    scenes = singles(rng) + doubles(rng)
    os.makedirs(args.out, exist_ok=True)
    for s in scenes:
        with open(os.path.join(args.out, s["name"] + ".json"), "w") as f:
            json.dump(s, f, indent=1)
            f.write("\n")
    print("wrote %d scenes to %s" % (len(scenes), args.out))


if __name__ == "__main__":
    main()
