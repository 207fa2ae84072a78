#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the scale suite (scenes/scale/*.json): the demo's boxes seen from 0.6, 1.2, 2 and 3 m
at 640x480 and 2048x1536, and a 1 m x 1 m printed board 2.5 m away at 1280x960 (issue 11).

The camera keeps the demo's set-up (f = 1100 px at 1280 px width, scaled with the width,
B = 0.12 m, looking down 44 degrees at the objects, the rig centred over them); only its distance
and the image size change. Standard library only; run from anywhere:
    python3 scenes/scale/make_scale_scenes.py
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
BASELINE = 0.12


def camera(width, height, eye_centre, look_at):
    f = 1100.0 * width / 1280.0
    # The left camera sits at -B/2 along the rig's x (world x here: the rig looks along +y).
    return {
        "width": width, "height": height, "fx": f, "fy": f, "cx": width / 2, "cy": height / 2,
        "baseline": BASELINE,
        "position": [round(eye_centre[0] - BASELINE / 2, 5), round(eye_centre[1], 5),
                     round(eye_centre[2], 5)],
        "look_at": [round(look_at[0] - BASELINE / 2, 5), look_at[1], look_at[2]],
        "noise": {"sigma": 1.5},
    }


def table(size=(1.2, 0.8)):
    return {"size": list(size), "texture": {"kind": "wood", "seed": 1, "plank_width": 0.2}}


LIGHTS = [{"type": "point", "position": [0.35, -0.45, 1.2], "intensity": 1.6, "radius": 0.03}]


def boxes(distance, width, height):
    # The demo's line of sight: from (0, -0.46, 0.5) to (0, 0, 0.05), 44 deg below horizontal.
    look_at = (0.0, 0.02, 0.05)
    d = (0.0, 0.46, -0.45)
    n = math.sqrt(sum(c * c for c in d))
    eye = tuple(look_at[i] - distance * d[i] / n for i in range(3))
    return {
        "format": "ecvgrasp-scene/1",
        "name": f"boxes-{distance:g}m-{width}x{height}",
        "category": "scale/boxes",
        "seed": 11,
        "camera": camera(width, height, eye, look_at),
        "lights": LIGHTS,
        "ambient": 0.25,
        "table": table(),
        "objects": [
            {"model": "../objects/saltbox.json", "position": [-0.13, 0.06], "rpy_deg": [0, 0, 30]},
            {"model": "../objects/tea_box.json", "position": [0.13, 0.08], "rpy_deg": [0, 0, -20]},
            {"model": "../objects/saltbox.json", "name": "saltbox_lying",
             "position": [0.0, -0.1], "rpy_deg": [90, 0, 20]},
        ],
    }


def board():
    # A 1 m x 1 m printed board standing upright on the table, its face 2.5 m from the camera.
    look_at = (0.0, -0.01, 0.5)
    eye = (0.0, -2.51, 0.6)
    return {
        "format": "ecvgrasp-scene/1",
        "name": "board-2.5m-1280x960",
        "category": "scale/board",
        "seed": 12,
        "camera": camera(1280, 960, eye, look_at),
        "lights": [{"type": "point", "position": [0.8, -1.8, 1.8], "intensity": 6.0,
                    "radius": 0.05}],
        "ambient": 0.25,
        "table": table((1.4, 0.8)),
        "objects": [
            {"model": {"name": "board", "shape": {"box": [1.0, 0.02, 1.0]},
                       "texture": {"kind": "label", "seed": 5, "base": "#f2efe6",
                                   "colours": ["#1f4fa3", "#d23a2f", "#f4c430", "#2e7d32"]},
                       "mass": 2.0, "friction": 0.5},
             "position": [0.0, 0.0]},
        ],
    }


def write(scene):
    path = os.path.join(HERE, scene["name"] + ".json")
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    for distance in (0.6, 1.2, 2.0, 3.0):
        for width, height in ((640, 480), (2048, 1536)):
            write(boxes(distance, width, height))
    write(board())
