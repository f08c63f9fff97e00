#!/usr/bin/env python3
"""The sensitivity study's report: what each unpublished parameter does to the drag.

For every finished run of examples/paper/sensitivity.toml and sensitivity-1g.toml (under RUNS),
this archives the run into DOCS/runs/NAME (scripts/archive-run.sh: summary.json, run.json,
every 2nd trajectory row, FIT.json), measures the cavity cone on the snapshot where the
projectile's centre is nearest 100 mm below the surface (`gdrag cavity`, into DOCS/cavity/NAME),
and, from every run archived in DOCS/runs (so also where out/ is gone), writes DOCS/table.md,
DOCS/table.csv and DOCS/fig_sensitivity.png/.svg: C_gd, the stress slope, φ and ρ_b at launch and the cone angle of each variant beside its baseline (the
campaign's own `baseline` bed at g = 0; the paper campaign's P9270_g1_v1.50 at 1 g).

    examples/paper/sensitivity_report.py [--runs out/sensitivity/runs] [--docs docs/sensitivity]
                                          [--gdrag build/release/src/gdrag/cli/gdrag]
Python's standard library only; gnuplot draws the figure.
"""
import argparse
import csv
import io
import json
import math
import os
import subprocess
import sys
from pathlib import Path

from report_runs import REPO, DEFAULT_GDRAG, archive, cone_of, measure_cone, replace_file, text

# What each bed changes from the presets (examples/paper/sensitivity*.toml), in table order.
VARIANTS = {
    "baseline": "presets: E 5 MPa, ν 0.3, μ 0.5, e 0.4, no rolling friction",
    "mu0.3": "μ = 0.3",
    "mu0.8": "μ = 0.8",
    "rolling0.1": "rolling friction μ_r = 0.1 (EPSD)",
    "E1MPa": "E = 1 MPa",
    "E20MPa": "E = 20 MPa (both steps halved)",
    "e0.3": "e = 0.3",
    "e0.5": "e = 0.5",
    "prepared-g0.1": "bed prepared at g̃ = 0.1",
    "dt-half": "time steps halved",
    "e0.3-prep-dt-half": "e = 0.3, settling and relaxation step halved",
    "mu0.8-prep-dt-half": "μ = 0.8, settling and relaxation step halved",
    "seed2": "presets, another random deposition (seed 2)",
    "seed3": "presets, another random deposition (seed 3)",
}
SHORT = {"baseline": "presets", "mu0.3": "μ 0.3", "mu0.8": "μ 0.8", "rolling0.1": "μ_r 0.1",
         "E1MPa": "E 1 MPa", "E20MPa": "E 20 MPa", "e0.3": "e 0.3", "e0.5": "e 0.5",
         "prepared-g0.1": "prepared at 0.1 g", "dt-half": "dt / 2",
         "e0.3-prep-dt-half": "e 0.3, prep. dt / 2", "mu0.8-prep-dt-half": "μ 0.8, prep. dt / 2",
         "seed2": "seed 2", "seed3": "seed 3"}
PAPER_CGD = 1.22  # the paper's simulated C_gd at g = 0 (reference §1)
CONE_DEPTH = 0.100  # m of the projectile's centre below the surface where the cone is measured


def row_of(archived, cavity):
    fit = json.loads((archived / "FIT.json").read_text())
    summary = json.loads((archived / "summary.json").read_text())
    cone_deg, cone_err_deg = cone_of(cavity)
    stress = fit["stress"]["through_zero"]
    return {
        "run": archived.name,
        "cgd": fit["cgd"], "cgd_err": fit["cgd_err"],
        "kappa": fit["kappa"],
        "stress_slope": stress["slope"] if stress else math.nan,
        "stress_slope_err": stress["slope_err"] if stress else math.nan,
        "packing_fraction": summary["bed"]["packing_fraction"],
        "bulk_density": summary["bed"]["bulk_density"],
        "cone_deg": cone_deg,
        "cone_err_deg": cone_err_deg,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=Path, default=REPO / "out" / "sensitivity" / "runs")
    parser.add_argument("--docs", type=Path, default=REPO / "docs" / "sensitivity")
    parser.add_argument("--gdrag", type=Path,
                        default=DEFAULT_GDRAG)
    args = parser.parse_args()
    docs, gdrag = args.docs.resolve(), args.gdrag.resolve()
    # Newly finished runs are archived first; the table is made from every archived run, so
    # that it can be made again where out/ is gone.
    for run_dir in sorted(args.runs.iterdir()) if args.runs.exists() else []:
        if (run_dir / "summary.json").exists():
            archive(run_dir, docs / "runs" / run_dir.name, gdrag)
    rows = {}
    for archived in sorted((docs / "runs").iterdir()) if (docs / "runs").exists() else []:
        cavity = measure_cone(args.runs / archived.name, docs / "cavity" / archived.name, gdrag,
                              CONE_DEPTH)
        rows[archived.name] = row_of(archived, cavity)
    # The 1 g baseline is the paper campaign's run (same bed and protocol); its cone is measured
    # here when its snapshots are still at hand.
    paper_run = REPO / "out" / "paper-campaign" / "runs" / "P9270_g1_v1.50"
    cavity = measure_cone(paper_run, docs / "cavity" / "P9270_g1_v1.50", gdrag, CONE_DEPTH)
    rows["paper:P9270_g1_v1.50"] = row_of(REPO / "docs" / "paper-campaign" / "runs" /
                                          "P9270_g1_v1.50", cavity)

    table = []
    for gravity in (0.0, 1.0):
        base_name = "baseline_g0_v1.50" if gravity == 0.0 else "paper:P9270_g1_v1.50"
        base = rows.get(base_name)
        for bed, label in VARIANTS.items():
            name = base_name if bed == "baseline" else f"{bed}_g{gravity:g}_v1.50"
            if name not in rows:
                continue
            r = dict(rows[name], bed=bed, change=label, g_tilde=gravity)
            r["cgd_change"] = r["cgd"] / base["cgd"] - 1 if base else math.nan
            table.append(r)
    if not table:
        sys.exit("sensitivity_report: no finished runs")

    docs.mkdir(parents=True, exist_ok=True)
    columns = ["g_tilde", "bed", "change", "run", "cgd", "cgd_err", "cgd_change", "kappa",
               "stress_slope", "stress_slope_err", "packing_fraction", "bulk_density", "cone_deg",
               "cone_err_deg"]
    rows_csv = io.StringIO(newline="")
    writer = csv.DictWriter(rows_csv, fieldnames=columns)
    writer.writeheader()
    for r in table:
        writer.writerow({c: r[c] for c in columns})
    replace_file(docs / "table.csv", rows_csv.getvalue())

    md = ["| g̃ | change from the presets | C_gd | vs baseline | κ (N/m) | stress slope | φ | "
          "ρ_b (kg/m³) | cone α (°) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in table:
        change = "" if r["bed"] == "baseline" else f"{100 * r['cgd_change']:+.1f} %"
        md.append(f"| {r['g_tilde']:g} | {r['change']} | {text(r['cgd'])} ± {text(r['cgd_err'])} | "
                  f"{change} | "
                  f"{text(r['kappa'], 2)} | {text(r['stress_slope'])} ± "
                  f"{text(r['stress_slope_err'])} | {text(r['packing_fraction'])} | "
                  f"{text(r['bulk_density'], 1)} | {text(r['cone_deg'], 1)} ± "
                  f"{text(r['cone_err_deg'], 1)} |")
    replace_file(docs / "table.md", "\n".join(md) + "\n")

    # The change of C_gd from its baseline, g = 0 and 1 g side by side; at g = 0 a line where the
    # paper's 1.22 would be.
    def percent(r):
        base = r["cgd"] / (1 + r["cgd_change"])
        return 100 * r["cgd_change"], 100 * r["cgd_err"] / base

    data = "\n".join(f"{i} {percent(r)[0]} {percent(r)[1]} {int(r['g_tilde'])}"
                     for i, r in enumerate(table))
    tics = ", ".join(f"\"{SHORT[r['bed']]}{' (1 g)' if r['g_tilde'] else ''}\" {i}"
                     for i, r in enumerate(table))
    base0 = next((r["cgd"] for r in table if r["bed"] == "baseline" and r["g_tilde"] == 0), None)
    paper_line = (f", {100 * (PAPER_CGD / base0 - 1)} dt 3 lw 1.5 lc rgb '#606060' "
                  f"title \"the paper's C_{{gd}} = {PAPER_CGD} (g = 0)\"" if base0 else "")
    for ext, terminal in (("png", "pngcairo size 1000,600"), ("svg", "svg size 1000,600")):
        script = f"""set terminal {terminal}
set output "{docs}/fig_sensitivity.{ext}.tmp"
$d << EOD
{data}
EOD
set grid ytics
set ylabel "C_{{gd}} against its baseline at v_0 = 1.5 m/s (%)"
set xtics ({tics}) rotate by -35 font ",10"
set xrange [-0.7:{len(table) - 0.3}]
set key below
set title "One change at a time from the presets (P9270, full size)"
plot 0 lw 1 lc rgb '#000000' notitle{paper_line}, \\
     $d using 1:($4 == 0 ? $2 : NaN):3 with yerrorbars pt 7 ps 1.3 lc rgb '#0072B2' title "g = 0", \\
     $d using 1:($4 == 1 ? $2 : NaN):3 with yerrorbars pt 5 ps 1.3 lc rgb '#D55E00' title "1 g"
"""
        subprocess.run(["gnuplot"], input=script, text=True, check=True)
        os.replace(docs / f"fig_sensitivity.{ext}.tmp", docs / f"fig_sensitivity.{ext}")
    print(f"wrote {docs}: {len(table)} rows")


if __name__ == "__main__":
    main()
