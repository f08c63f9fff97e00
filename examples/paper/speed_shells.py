#!/usr/bin/env python3
"""How far from the projectile the grains move, snapshot by snapshot.

For each particle snapshot of a run (RUN/snapshots/*.vtp, as `gdrag run` writes them) this
prints the time since the launch, and for each quiet speed Q: the fraction of the bed's grains
faster than Q (the larger of the grain's speed and its spin's surface speed, as adaptive mode
judges them), and the distance from the projectile's centre within which 90 % of those lie.
A sharp edge between moving and resting grains shows as a radius that hardly depends on Q.

    PYTHONPATH=build/release/python examples/paper/speed_shells.py RUN \
        [--quiet 0.002 0.005 0.01] [--every 2]

Reads the snapshots with the gdrag Python module (built with the project when pybind11 and NumPy
are found).
"""
import argparse
import json
from pathlib import Path

import gdrag  # first: an interpreter without the module's NumPy is told which one to use

import numpy as np


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("--quiet", type=float, nargs="+", default=[0.002, 0.005, 0.01],
                        help="quiet speeds, m/s")
    parser.add_argument("--every", type=int, default=1, help="every n-th snapshot")
    args = parser.parse_args()
    launch = json.loads((args.run / "trajectory.json").read_text())["launch_time"]
    snapshots = sorted((args.run / "snapshots").glob("*.vtp"))[1::args.every]
    header = " | ".join(f"faster than {1000 * q:g} mm/s: of the bed, 90 % within" for q in args.quiet)
    print(f"| time after launch | {header} |")
    print("|---|" + "---|" * len(args.quiet))
    for path in snapshots:
        snapshot = gdrag.read_snapshot(str(path))
        p = snapshot["particles"]
        grain = p["kind"] == 0
        x = np.column_stack([p["x"], p["y"], p["z"]])
        v = np.column_stack([p["vx"], p["vy"], p["vz"]])
        w = np.column_stack([p["wx"], p["wy"], p["wz"]])
        centre = x[np.flatnonzero(~grain)[0]]
        speed = np.maximum(np.linalg.norm(v, axis=1), np.linalg.norm(w, axis=1) * p["radius"])[grain]
        distance = np.linalg.norm(x[grain] - centre, axis=1)
        cells = []
        for q in args.quiet:
            moving = distance[speed > q]
            reach = f"{1000 * np.quantile(moving, 0.9):.0f} mm" if moving.size else "–"
            cells.append(f"{100 * moving.size / grain.sum():.0f} %, {reach}")
        print(f"| {1000 * (snapshot['time'] - launch):.0f} ms | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
