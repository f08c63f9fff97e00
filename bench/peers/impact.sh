#!/usr/bin/env bash
# One impact, two codes: LIGGGHTS 3.8 (../shared/bench/liggghts-impact-ug.in) and gdrag
# (gdrag-impact-ug.toml) hit LIGGGHTS' own settled 50k bed at g = 0 and 1.5 m/s after a 0.05 s
# relaxation, and `gdrag fit` fits both trajectories the same way (the same bulk density, gdrag's
# relaxed bed's, and the same surface height). Writes into OUT:
#   gdrag/     trajectory.csv + .json (every 2nd row), summary.json, FIT.json, fit.txt
#   liggghts/  trajectory.csv + .json (LIGGGHTS' `fix print` of z, vz, fz every 20 steps, the
#              step turned into time), FIT.json, fit.txt, log.txt (LIGGGHTS' screen output)
#   comparison.png/.svg  v against depth for both, with each fit; comparison.json  both fits
# Needs `scripts/install-deps.sh --peers` (LIGGGHTS). About 2 minutes for gdrag and 8 for
# LIGGGHTS on one core.
#
# Usage: bench/peers/impact.sh OUT [THREADS=1]
#   GDRAG_RUN=DIR     take gdrag's run from DIR (a finished `gdrag run` of gdrag-impact-ug.toml)
#   LIGGGHTS_RUN=DIR  take LIGGGHTS' traj.txt and screen log (liggghts.log) from DIR
set -euo pipefail
if [[ $# -lt 1 ]]; then
  echo "usage: $0 OUT [THREADS=1]" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
shared=$(cd "$repo/../shared/bench" && pwd)
gdrag=$(realpath "${GDRAG:-$repo/build/release/src/gdrag/cli/gdrag}")
threads=${2:-1}
command -v liggghts > /dev/null || { echo "$0: liggghts not found (scripts/install-deps.sh --peers)" >&2; exit 1; }
mkdir -p "$1"
out=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# gdrag: its run folder in the work area, the archive (every 2nd row) in OUT, paths relative.
gdrag_run=${GDRAG_RUN:-}
if [[ -z $gdrag_run ]]; then
  gdrag_run=$work/gdrag
  "$gdrag" run "$here/gdrag-impact-ug.toml" --out "$gdrag_run" --threads "$threads" --quiet \
    > "$work/gdrag.log"
fi
gdrag_run=$(cd "$gdrag_run" && pwd)
rm -rf "$out/gdrag"
ROOT=$(dirname "$gdrag_run") "$repo/scripts/archive-run.sh" "$gdrag_run" "$out/gdrag" 2 > /dev/null
meta() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$@"; }
bulk_density=$(meta "$out/gdrag/trajectory.json" bulk_density)
surface_z=$(meta "$out/gdrag/trajectory.json" surface_z)

# LIGGGHTS: the input as shared, on the two-type data file its header asks for.
liggghts_run=${LIGGGHTS_RUN:-}
if [[ -z $liggghts_run ]]; then
  liggghts_run=$work/liggghts
  mkdir -p "$liggghts_run"
  (
    cd "$liggghts_run"
    sed '4s/1 atom types/2 atom types/' "$shared/bed50k.data" > bed50k-2types.data
    liggghts -in "$shared/liggghts-impact-ug.in" > liggghts.log 2>&1
  )
fi
mkdir -p "$out/liggghts"
cp "$liggghts_run/liggghts.log" "$out/liggghts/log.txt"
# traj.txt: "step z vz fz" every 20 steps from the impact's first step; dt 5e-6 s.
awk -v dt=5e-6 'NR == 1 || /^#/ { next }
  NF == 4 { if (first == "") { first = $1; print "time,z,vz,fz" }
            printf "%.10g,%s,%s,%s\n", ($1 - first) * dt, $2, $3, $4 }' "$liggghts_run/traj.txt" \
  > "$out/liggghts/trajectory.csv"
cat > "$out/liggghts/trajectory.json" << EOF
{"mass": 0.01572, "diameter": 0.032, "bulk_density": $bulk_density, "gravity": 0.0,
 "surface_z": $surface_z, "floor_z": 0.0, "v0": 1.5,
 "source": "LIGGGHTS 3.8, ../shared/bench/liggghts-impact-ug.in (bulk density and surface from gdrag's run of the same bed)"}
EOF

for code in gdrag liggghts; do  # from OUT, so that the fits name their files relatively
  (cd "$out" && "$gdrag" fit "$code/trajectory.csv" --bins 6 --out "$code/FIT.json" \
    --residuals "$work/$code-residuals.csv" > "$code/fit.txt")
done

python3 - "$out" << 'EOF'
import json, sys
out = sys.argv[1]
fits = {code: json.load(open(f"{out}/{code}/FIT.json")) for code in ("gdrag", "liggghts")}
json.dump(fits, open(f"{out}/comparison.json.tmp", "w"), indent=2)
EOF
mv "$out/comparison.json.tmp" "$out/comparison.json"

cgd() { python3 -c "import json,sys; f=json.load(open(sys.argv[1])); print(f\"{f['cgd']:.3f}\")" "$1"; }
for ext in png svg; do
  terminal=$([[ $ext == png ]] && echo "pngcairo size 900,600" || echo "svg size 900,600")
  gnuplot << EOF
set terminal $terminal
set output "$out/comparison.$ext.tmp"
set datafile separator ","
set xlabel "depth below the surface (m)"
set ylabel "|v_z| (m/s)"
set grid
set key top right
set title "The shared 50k bed at g = 0, 1.5 m/s: gdrag and LIGGGHTS 3.8"
plot "$work/gdrag-residuals.csv" using 2:3 every ::1 with points pt 7 ps 0.4 lc rgb "#0072b2" title "gdrag", \
     "" using 2:4 every ::1 with lines lw 2 lc rgb "#0072b2" title "gdrag fit, C_{gd} = $(cgd "$out/gdrag/FIT.json")", \
     "$work/liggghts-residuals.csv" using 2:3 every ::1 with points pt 6 ps 0.5 lc rgb "#d55e00" title "LIGGGHTS", \
     "" using 2:4 every ::1 with lines lw 2 dt 2 lc rgb "#d55e00" title "LIGGGHTS fit, C_{gd} = $(cgd "$out/liggghts/FIT.json")"
EOF
  mv "$out/comparison.$ext.tmp" "$out/comparison.$ext"
done
echo "wrote $out: gdrag C_gd $(cgd "$out/gdrag/FIT.json"), LIGGGHTS C_gd $(cgd "$out/liggghts/FIT.json")"
