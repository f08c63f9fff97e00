#!/usr/bin/env python3
"""What adaptive activity costs in drag and gains in time: full-size runs, exact against adaptive.

Every finished run under RUNS named CASE_MODE (MODE "exact", "adaptive", or either with
"-LABEL" for a variant, such as exact mode with another skin: a round-off realisation that shows
the spread of exact runs from one bed; CASE a paper-campaign run such as P9270_g1_v1.50, from
the same relaxed bed in every mode) is
archived into DOCS/runs/CASE_MODE (scripts/archive-run.sh), fitted again with a block bootstrap
(FIT-bootstrap.json: the C_gd error that the run-to-run spread is judged by) and, at g = 0, its
cavity cone measured where the projectile's centre is 100 mm below the surface (DOCS/cavity/).
From every archived run this writes DOCS/table.md and DOCS/table.csv: each mode's C_gd, κ,
stress slope, force peak, depth, impact time and cone, their change from exact mode, and the
impact's wall time, particle-steps/s and speed-up.

    examples/paper/activity_report.py [--runs out/activity/runs] [--docs docs/activity]
                                      [--gdrag build/release/src/gdrag/cli/gdrag]
Python's standard library only.
"""
import argparse
import json
import math
from pathlib import Path

from report_runs import (REPO, DEFAULT_GDRAG, archive, cone_of, impact_stage, measure_cone,
                         relative, replace_file, run, text, write_csv)

CONE_DEPTH = 0.100  # m below the surface, as the sensitivity study measures its cones
BOOTSTRAP = ["--bootstrap", "200", "--seed", "1"]


def case_and_mode(name):
    """"P9270_g1_v1.50_adaptive-q0.02" -> ("P9270_g1_v1.50", "adaptive-q0.02")."""
    case, mode = name.rsplit("_", 1)
    if mode.split("-", 1)[0] not in ("exact", "adaptive"):
        raise SystemExit(f"activity_report: {name}: the mode must be exact or adaptive[-LABEL]")
    return case, mode


def bootstrap_fit(archived, gdrag):
    out = archived / "FIT-bootstrap.json"
    if not out.exists():
        run([gdrag, "fit", "trajectory.csv", "--out", out.name, *BOOTSTRAP], cwd=archived)
    return json.loads(out.read_text())


def row_of(archived, gdrag, cavity):
    fit = json.loads((archived / "FIT.json").read_text())
    boot = bootstrap_fit(archived, gdrag)["bootstrap"]
    summary = json.loads((archived / "summary.json").read_text())
    impact = impact_stage(summary)
    stress = fit["stress"]["through_zero"]
    cone_deg, cone_err_deg = cone_of(cavity)
    return {
        "frozen_fraction": impact.get("frozen_fraction", 0.0),
        "cgd": fit["cgd"], "cgd_err": boot["cgd_err"] if boot else fit["cgd_err"],
        "kappa": fit["kappa"] if fit["kappa_fitted"] else math.nan,
        "stress_slope": stress["slope"] if stress else math.nan,
        "force_peak": fit["force_peak"]["force"],
        "max_depth": summary["impact"]["max_depth"],
        "impact_time": impact["simulated_time"],
        "ended_by": impact["ended_by"],
        "cone_deg": cone_deg, "cone_err_deg": cone_err_deg,
        "wall": impact["wall_time"],
        "particle_steps_per_second": impact["particle_steps_per_second"],
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=Path, default=REPO / "out" / "activity" / "runs")
    parser.add_argument("--docs", type=Path, default=REPO / "docs" / "activity")
    parser.add_argument("--gdrag", type=Path, default=DEFAULT_GDRAG)
    args = parser.parse_args()
    docs, gdrag = args.docs.resolve(), args.gdrag.resolve()
    for run_dir in sorted(args.runs.iterdir()) if args.runs.exists() else []:
        if (run_dir / "summary.json").exists():
            archive(run_dir, docs / "runs" / run_dir.name, gdrag)
    rows = []
    for archived in sorted((docs / "runs").iterdir()) if (docs / "runs").exists() else []:
        case, mode = case_and_mode(archived.name)
        at_zero_g = "_g0_" in case + "_"
        cavity = (measure_cone(args.runs / archived.name, docs / "cavity" / archived.name, gdrag,
                               CONE_DEPTH) if at_zero_g else None)
        rows.append(dict(row_of(archived, gdrag, cavity), case=case, mode=mode))
    if not rows:
        raise SystemExit("activity_report: no finished runs")
    # Exact first in each case: the reference of the others.
    rows.sort(key=lambda r: (r["case"], r["mode"] != "exact", not r["mode"].startswith("exact"),
                             r["mode"]))
    exact = {r["case"]: r for r in rows if r["mode"] == "exact"}
    for r in rows:
        e = exact.get(r["case"])
        r["cgd_change"] = relative(r["cgd"], e["cgd"]) if e else math.nan
        r["cgd_shift_sigma"] = (r["cgd"] - e["cgd"]) / e["cgd_err"] if e else math.nan
        r["kappa_change"] = relative(r["kappa"], e["kappa"]) if e else math.nan
        r["stress_slope_change"] = relative(r["stress_slope"], e["stress_slope"]) if e else math.nan
        r["force_peak_change"] = relative(r["force_peak"], e["force_peak"]) if e else math.nan
        r["max_depth_change"] = relative(r["max_depth"], e["max_depth"]) if e else math.nan
        r["speedup"] = e["wall"] / r["wall"] if e else math.nan

    columns = ["case", "mode", "frozen_fraction", "cgd", "cgd_err", "cgd_change",
               "cgd_shift_sigma", "kappa", "kappa_change", "stress_slope", "stress_slope_change",
               "force_peak", "force_peak_change", "max_depth", "max_depth_change", "impact_time",
               "ended_by", "cone_deg", "cone_err_deg", "wall", "particle_steps_per_second",
               "speedup"]
    docs.mkdir(parents=True, exist_ok=True)
    write_csv(docs / "table.csv", columns, rows)

    def change(r, key):
        return "" if r["mode"] == "exact" else f" ({100 * r[key]:+.1f} %)"

    md = ["| run | mode | frozen | C_gd ± bootstrap | shift (σ) | κ (N/m) | stress slope | "
          "F_p (N) | max depth (mm) | impact (s) | cone α (°) | wall (s) | particle-steps/s | "
          "speed-up |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        shift = "" if r["mode"] == "exact" else f"{r['cgd_shift_sigma']:+.2f}"
        md.append(
            f"| {r['case']} | {r['mode']} | {100 * r['frozen_fraction']:.0f} % | "
            f"{text(r['cgd'])} ± {text(r['cgd_err'])}{change(r, 'cgd_change')} | {shift} | "
            f"{text(r['kappa'], 2)}{'' if math.isnan(r['kappa']) else change(r, 'kappa_change')} | "
            f"{text(r['stress_slope'])}{change(r, 'stress_slope_change')} | "
            f"{text(r['force_peak'], 4)}{change(r, 'force_peak_change')} | "
            f"{text(1000 * r['max_depth'], 1)}{change(r, 'max_depth_change')} | "
            f"{text(r['impact_time'], 4)} | {text(r['cone_deg'], 1)} ± {text(r['cone_err_deg'], 1)} | "
            f"{text(r['wall'], 1)} | {r['particle_steps_per_second']:.3g} | "
            f"{'' if r['mode'] == 'exact' else text(r['speedup'], 2) + '×'} |")
    replace_file(docs / "table.md", "\n".join(md) + "\n")
    print(f"wrote {docs}: {len(rows)} runs")


if __name__ == "__main__":
    main()
