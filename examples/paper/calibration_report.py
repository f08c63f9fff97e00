#!/usr/bin/env python3
"""The paper calibration's report: archive its finished runs, rebuild its outputs from them.

Every finished run of examples/paper/calibration.toml under RUNS is archived into DOCS/runs/LABEL
(scripts/archive-run.sh: run.json, summary.json, outcome.json, the trajectory, FIT.json), once:
every 2nd trajectory row of a run already measured (its outcome.json, which gdrag calibrate
writes once the run's whole set is done, holds what it measured from all of them), every row of
a run whose set is not done yet (the calibration will measure it from the archived copy). Then

    gdrag calibrate examples/paper/calibration.toml --report --archived DOCS/runs --out DOCS

rebuilds DOCS/calibration.json, misfit.csv, misfit.md, fig_misfit.png/.svg and calibrated.toml
from the archived runs alone: each run's outcome.json holds what it measured, so the thinned
rows change nothing, and the sets come out as the calibration chose them.

    examples/paper/calibration_report.py [--runs out/calibration/runs] [--docs docs/calibration]
                                         [--gdrag build/release/src/gdrag/cli/gdrag]
Python's standard library only.
"""
import argparse
import json
from pathlib import Path

from report_runs import REPO, DEFAULT_GDRAG, archive, run


def finished(run_dir):
    """A run gdrag run finished: its summary.json (written last, whole) and its trajectory."""
    try:
        json.loads((run_dir / "summary.json").read_text())
    except (OSError, ValueError):
        return False
    return (run_dir / "trajectory.csv").exists()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=Path, default=REPO / "out" / "calibration" / "runs")
    parser.add_argument("--docs", type=Path, default=REPO / "docs" / "calibration")
    parser.add_argument("--gdrag", type=Path, default=DEFAULT_GDRAG)
    args = parser.parse_args()
    archived = args.docs / "runs"
    archived.mkdir(parents=True, exist_ok=True)
    if args.runs.is_dir():
        for run_dir in sorted(args.runs.iterdir()):
            if (run_dir / "outcome.json").exists():
                archive(run_dir, archived / run_dir.name, args.gdrag)
            elif finished(run_dir):
                archive(run_dir, archived / run_dir.name, args.gdrag, every=1)
    done = run([args.gdrag, "calibrate", REPO / "examples" / "paper" / "calibration.toml",
                "--report", "--archived", archived, "--out", args.docs])
    print(done.stdout, end="")


if __name__ == "__main__":
    main()
