"""What the paper-campaign reports share: archiving a finished run and measuring its cavity cone.

Imported by sensitivity_report.py, activity_report.py and activity_campaign_report.py (Python's
standard library only).
"""
import csv
import io
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DEFAULT_GDRAG = REPO / "build" / "release" / "src" / "gdrag" / "cli" / "gdrag"


def run(command, **kwargs):
    """Runs a command; on failure, exits naming it with its error output."""
    done = subprocess.run([str(c) for c in command], text=True, capture_output=True, **kwargs)
    if done.returncode != 0:
        sys.exit(f"{Path(sys.argv[0]).stem}: {' '.join(map(str, command))} failed:\n{done.stderr}")
    return done


def snapshot_near_depth(run_dir, depth):
    """The snapshot where the projectile's centre is nearest `depth` (m) below the surface."""
    pvd = run_dir / "impact.pvd"
    if not pvd.exists():
        return None
    frames = [(float(d.get("timestep")), run_dir / d.get("file"))
              for d in ElementTree.parse(pvd).getroot().iter("DataSet")]
    with open(run_dir / "trajectory.csv") as f:
        rows = [(float(r["time"]), float(r["z"])) for r in csv.DictReader(f)]
    meta = json.loads((run_dir / "trajectory.json").read_text())
    target = meta["surface_z"] - depth

    def centre_at(t):  # the series' times, like the trajectory's, start at the launch
        return min(rows, key=lambda r: abs(r[0] - t))[1]

    return min(frames, key=lambda f: abs(centre_at(f[0]) - target))[1]


def archive(run_dir, dest, gdrag, every=2):
    """scripts/archive-run.sh of a finished run (every `every`-th trajectory row), once: an
    archived run is kept as it is."""
    if not dest.exists():
        dest.parent.mkdir(parents=True, exist_ok=True)
        run([REPO / "scripts" / "archive-run.sh", run_dir, dest, every],
            env={**os.environ, "GDRAG": str(gdrag)})


def measure_cone(run_dir, dest, gdrag, depth):
    """`gdrag cavity` of the snapshot nearest `depth` below the surface into dest, once."""
    out = dest / "cavity.json"
    if out.exists():
        return json.loads(out.read_text())
    snapshot = snapshot_near_depth(run_dir, depth) if run_dir.exists() else None
    if snapshot is None:
        return None
    dest.mkdir(parents=True, exist_ok=True)
    # From the repository root, so that cavity.json names the snapshot by a relative path.
    run([gdrag, "cavity", os.path.relpath(snapshot, REPO), "--out", os.path.relpath(dest, REPO)],
        cwd=REPO)
    return json.loads(out.read_text())


def cone_of(cavity):
    """(opening angle, its error) in degrees, or NaNs where no cone was fitted."""
    cone = cavity["snapshots"][0]["cone"] if cavity else None
    if cone is None or not cone.get("valid"):
        return math.nan, math.nan
    return cone["opening_angle_deg"], cone["opening_angle_error_deg"]


def text(value, digits=3):
    """A table cell: the value to `digits` decimals, or a dash where there is none."""
    missing = value is None or (isinstance(value, float) and math.isnan(value))
    return "–" if missing else f"{value:.{digits}f}"


def impact_stage(summary):
    """The impact stage's entry of a run's summary.json."""
    return next(s for s in summary["stages"] if s["stage"] == "impact")


def relative(value, reference):
    """value / reference − 1, or NaN where there is no reference."""
    return value / reference - 1 if reference and not math.isnan(reference) else math.nan


def write_csv(path, columns, rows):
    """rows (dicts holding at least `columns`) as CSV, through replace_file."""
    table = io.StringIO(newline="")
    writer = csv.DictWriter(table, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({c: r[c] for c in columns})
    replace_file(path, table.getvalue())


def replace_file(path, content):
    """Writes content to path through a temporary file, so that a reader never sees half of it."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(content)
    os.replace(tmp, path)
