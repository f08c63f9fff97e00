#!/usr/bin/env python3
"""The paper's campaign in adaptive mode against the committed exact campaign.

Each finished run under RUNS/LABEL (a run line of `gdrag campaign examples/paper/campaign.toml
--list` with another --out and `--set 'simulation.activity="adaptive"'`, from the campaign's
own beds) gets the exact run's run.json with that setting added, and is archived into
DOCS/runs/LABEL (scripts/archive-run.sh). `gdrag summarize` over the archived runs writes
DOCS/summary.* and the figures, as for docs/paper-campaign/. From both summaries this writes
DOCS/comparison.md and DOCS/comparison.csv: each run's C_gd, κ, stress slope and wall time in
both modes, the laws of both campaigns side by side, and the campaign's wall time. Where
FIXED/LABEL holds the same run made with the quiet speed alone (archived the same way, with
`simulation.activity_quiet_fraction=0`), its C_gd, κ and wall time join the row.

    examples/paper/activity_campaign_report.py [--runs out/paper-campaign-adaptive/runs]
        [--docs docs/activity/campaign] [--exact docs/paper-campaign]
        [--fixed docs/activity/campaign/fixed-quiet-speed]
        [--gdrag build/release/src/gdrag/cli/gdrag]
Python's standard library only.
"""
import argparse
import json
import math
from pathlib import Path

from report_runs import (REPO, DEFAULT_GDRAG, archive, impact_stage, relative, replace_file, run,
                         text, write_csv)

ADAPTIVE_SETTING = 'simulation.activity="adaptive"'


def label_adaptive(run_dir, exact_runs):
    """The exact run's run.json with the adaptive setting added, into the finished run."""
    exact = json.loads((exact_runs / run_dir.name / "run.json").read_text())
    if ADAPTIVE_SETTING not in exact["set"]:
        exact["set"].append(ADAPTIVE_SETTING)
    replace_file(run_dir / "run.json", json.dumps(exact, indent=2) + "\n")


def runs_by_label(summary):
    return {r["run"]: r for r in summary["runs"]}


def stress_slope(fit):
    stress = fit.get("stress", {}).get("through_zero") if fit else None
    return stress["slope"] if stress else math.nan


def percent(change):
    return "" if math.isnan(change) else f" ({100 * change:+.1f} %)"


def impact_figures(archived):
    """From a run's summary.json: the impact stage's frozen share, quiet speed in force, wall and
    simulated time (s), and the projectile's deepest point (mm)."""
    summary = json.loads((archived / "summary.json").read_text())
    stage = impact_stage(summary)
    return {"frozen_fraction": stage.get("frozen_fraction", math.nan),
            "quiet_speed": stage.get("activity_quiet_speed", math.nan),
            "wall": stage["wall_time"], "duration": stage["simulated_time"],
            "depth": 1000 * summary["impact"]["max_depth"]}


def fixed_quiet_speed_run(fixed, label):
    """C_gd, κ and wall time of the run made with the quiet speed alone, or NaNs."""
    archived = fixed / label
    if not (archived / "FIT.json").exists():
        return {"cgd_fixed": math.nan, "kappa_fixed": math.nan, "wall_fixed": math.nan}
    fit = json.loads((archived / "FIT.json").read_text())
    return {"cgd_fixed": fit["cgd"], "kappa_fixed": fit["kappa"] if fit["kappa_fitted"] else math.nan,
            "wall_fixed": impact_figures(archived)["wall"]}


def law_lines(exact, adaptive):
    """The laws of the two summaries, side by side."""
    lines = ["| law | exact | adaptive |", "|---|---|---|"]
    groups_e = {(g["g_tilde"], round(g["bulk_density"], 1)): g for g in exact["laws"]["cgd_groups"]}
    for group in adaptive["laws"]["cgd_groups"]:
        key = (group["g_tilde"], round(group["bulk_density"], 1))
        e = groups_e.get(key)
        if e is None:
            continue
        name = f"ρ_b {key[1]} kg/m³, g̃ = {key[0]:g}"
        lines.append(f"| C_gd, {name} (mean ± error, {group['cgd']['runs']} runs) | "
                     f"{text(e['cgd']['mean'])} ± {text(e['cgd']['error'])} | "
                     f"{text(group['cgd']['mean'])} ± {text(group['cgd']['error'])} |")
        fe, fa = e.get("inverse_speed_fit"), group.get("inverse_speed_fit")
        if fe and fa:
            lines.append(f"| k (m/s), {name} | {text(fe['slope'], 2)} ± {text(fe['slope_err'], 2)} | "
                         f"{text(fa['slope'], 2)} ± {text(fa['slope_err'], 2)} |")
            lines.append(f"| C∞, {name} | {text(fe['intercept'], 2)} ± "
                         f"{text(fe['intercept_err'], 2)} | {text(fa['intercept'], 2)} ± "
                         f"{text(fa['intercept_err'], 2)} |")
        if e.get("kappa") and group.get("kappa"):
            lines.append(f"| κ (N/m), {name} | {text(e['kappa']['mean'], 2)} | "
                         f"{text(group['kappa']['mean'], 2)} |")
    se, sa = exact["laws"]["stress"]["through_zero"], adaptive["laws"]["stress"]["through_zero"]
    if se and sa:
        lines.append(f"| stress slope, all g = 0 runs | {text(se['slope'])} ± {text(se['slope_err'])} "
                     f"| {text(sa['slope'])} ± {text(sa['slope_err'])} |")
    peaks_e = {p["g_tilde"]: p for p in exact["laws"]["peak_laws"]["fits"]}
    for p in adaptive["laws"]["peak_laws"]["fits"]:
        e = peaks_e.get(p["g_tilde"])
        if e:
            lines.append(f"| β of F_p/ρ_b = w (v0/v_b)^β, g̃ = {p['g_tilde']:g} | "
                         f"{text(e['beta'], 2)} ± {text(e['beta_err'], 2)} | "
                         f"{text(p['beta'], 2)} ± {text(p['beta_err'], 2)} |")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=Path, default=REPO / "out" / "paper-campaign-adaptive" / "runs")
    parser.add_argument("--docs", type=Path, default=REPO / "docs" / "activity" / "campaign")
    parser.add_argument("--exact", type=Path, default=REPO / "docs" / "paper-campaign")
    parser.add_argument("--fixed", type=Path,
                        default=REPO / "docs" / "activity" / "campaign" / "fixed-quiet-speed")
    parser.add_argument("--gdrag", type=Path, default=DEFAULT_GDRAG)
    args = parser.parse_args()
    docs, exact_docs, gdrag = args.docs.resolve(), args.exact.resolve(), args.gdrag.resolve()
    for run_dir in sorted(args.runs.iterdir()) if args.runs.exists() else []:
        if (run_dir / "summary.json").exists() and not (docs / "runs" / run_dir.name).exists():
            label_adaptive(run_dir, exact_docs / "runs")
            archive(run_dir, docs / "runs" / run_dir.name, gdrag)
    archived = sorted(p for p in (docs / "runs").iterdir()) if (docs / "runs").exists() else []
    if not archived:
        raise SystemExit("activity_campaign_report: no finished runs")
    run([gdrag, "summarize", *[p.relative_to(REPO) for p in archived], "--out",
         docs.relative_to(REPO)], cwd=REPO)
    exact = json.loads((exact_docs / "summary.json").read_text())
    adaptive = json.loads((docs / "summary.json").read_text())
    exact_runs, adaptive_runs = runs_by_label(exact), runs_by_label(adaptive)

    rows = []
    for label, a in adaptive_runs.items():
        e = exact_runs[label]
        fe, fa = impact_figures(exact_docs / "runs" / label), impact_figures(docs / "runs" / label)
        rows.append({
            "run": label,
            "frozen_fraction": fa["frozen_fraction"],
            "quiet_speed": fa["quiet_speed"],
            "cgd_exact": e["fit"]["cgd"], "cgd_adaptive": a["fit"]["cgd"],
            "cgd_change": relative(a["fit"]["cgd"], e["fit"]["cgd"]),
            "kappa_exact": e["fit"]["kappa"] if e["fit"]["kappa_fitted"] else math.nan,
            "kappa_adaptive": a["fit"]["kappa"] if a["fit"]["kappa_fitted"] else math.nan,
            "stress_slope_exact": stress_slope(e["fit"]),
            "stress_slope_adaptive": stress_slope(a["fit"]),
            "depth_exact": fe["depth"], "depth_adaptive": fa["depth"],
            "duration_exact": fe["duration"], "duration_adaptive": fa["duration"],
            "wall_exact": e["simulation"]["wall_time"], "wall_adaptive": a["simulation"]["wall_time"],
            **fixed_quiet_speed_run(args.fixed, label),
        })
    for r in rows:
        r["kappa_change"] = relative(r["kappa_adaptive"], r["kappa_exact"])
        r["stress_slope_change"] = relative(r["stress_slope_adaptive"], r["stress_slope_exact"])
        r["speedup"] = r["wall_exact"] / r["wall_adaptive"]
        r["cgd_fixed_change"] = relative(r["cgd_fixed"], r["cgd_exact"])
    write_csv(docs / "comparison.csv", list(rows[0].keys()), rows)

    md = ["| run | quiet speed (mm/s) | frozen | C_gd exact → adaptive | κ (N/m) exact → adaptive | "
          "stress slope exact → adaptive | depth (mm) | impact (s) | "
          "wall exact (shared cores) → adaptive (s) | ratio | C_gd, wall (s) with 1 cm/s alone |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        kappa = ("–" if math.isnan(r["kappa_exact"]) else
                 f"{text(r['kappa_exact'], 2)} → {text(r['kappa_adaptive'], 2)}"
                 f"{percent(r['kappa_change'])}")
        fixed = ("" if math.isnan(r["cgd_fixed"]) else
                 f"{text(r['cgd_fixed'])}{percent(r['cgd_fixed_change'])}, {text(r['wall_fixed'], 0)}")
        md.append(f"| {r['run']} | {1000 * r['quiet_speed']:.2f} | {100 * r['frozen_fraction']:.0f} % | "
                  f"{text(r['cgd_exact'])} → {text(r['cgd_adaptive'])}{percent(r['cgd_change'])} | "
                  f"{kappa} | {text(r['stress_slope_exact'])} → {text(r['stress_slope_adaptive'])}"
                  f"{percent(r['stress_slope_change'])} | {text(r['depth_exact'], 1)} → "
                  f"{text(r['depth_adaptive'], 1)} | {text(r['duration_exact'], 3)} → "
                  f"{text(r['duration_adaptive'], 3)} | {text(r['wall_exact'], 0)} → "
                  f"{text(r['wall_adaptive'], 0)} | {text(r['speedup'], 2)} | {fixed} |")
    total_exact = sum(r["wall_exact"] for r in rows)
    total_adaptive = sum(r["wall_adaptive"] for r in rows)
    md += ["", f"The {len(rows)} impacts: {total_exact / 3600:.2f} h exact (the committed campaign, "
           f"which shared the cores), {total_adaptive / 3600:.2f} h adaptive.", "",
           *law_lines(exact, adaptive)]
    replace_file(docs / "comparison.md", "\n".join(md) + "\n")
    print(f"wrote {docs}: {len(rows)} runs")


if __name__ == "__main__":
    main()
