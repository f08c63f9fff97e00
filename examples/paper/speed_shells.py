#!/usr/bin/env python3
"""How far from the projectile the grains move, snapshot by snapshot.

For each particle snapshot of a run (RUN/snapshots/*.vtp, as `gdrag run` writes them) this
prints the time since the launch, and for each quiet speed Q: the fraction of the bed's grains
faster than Q (the larger of the grain's speed and its spin's surface speed, as adaptive mode
judges them), and the distance from the projectile's centre within which 90 % of those lie.
A sharp edge between moving and resting grains shows as a radius that hardly depends on Q.

    examples/paper/speed_shells.py RUN [--quiet 0.002 0.005 0.01] [--every 2]

Needs NumPy (Debian's python3-numpy).
"""
import argparse
import json
import re
from pathlib import Path

import numpy as np

TYPES = {"Float64": "<f8", "Int64": "<i8", "Int32": "<i4"}


def read_vtp(path):
    """The point arrays of a VTK PolyData file with raw appended data, and its TimeValue."""
    raw = path.read_bytes()
    marker = raw.index(b'<AppendedData encoding="raw">')
    head = raw[:marker].decode()
    data = raw.index(b"_", marker) + 1
    arrays = {}
    for tag in re.findall(r"<DataArray [^>]*>", head):
        attributes = dict(re.findall(r'(\w+)="([^"]*)"', tag))
        name, components = attributes["Name"], int(attributes.get("NumberOfComponents", 1))
        start = data + int(attributes["offset"])
        size = int(np.frombuffer(raw[start:start + 8], "<u8")[0])  # UInt64 header: bytes
        values = np.frombuffer(raw[start + 8:start + 8 + size], TYPES[attributes["type"]])
        arrays[name] = values.reshape(-1, components) if components > 1 else values
    return arrays, float(arrays["TimeValue"][0])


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
        a, time = read_vtp(path)
        grain = a["kind"] == 0
        centre = a["Points"][np.flatnonzero(~grain)[0]]
        speed = np.maximum(np.linalg.norm(a["velocity"], axis=1),
                           np.linalg.norm(a["angular_velocity"], axis=1) * a["radius"])[grain]
        distance = np.linalg.norm(a["Points"][grain] - centre, axis=1)
        cells = []
        for q in args.quiet:
            moving = distance[speed > q]
            reach = f"{1000 * np.quantile(moving, 0.9):.0f} mm" if moving.size else "–"
            cells.append(f"{100 * moving.size / grain.sum():.0f} %, {reach}")
        print(f"| {1000 * (time - launch):.0f} ms | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
