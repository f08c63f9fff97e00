#!/usr/bin/env bash
# Side-by-side throughput on a settled bed: gdrag on 1 and 2 threads and on 2 MPI ranks of one
# thread each, LIGGGHTS 3.8 on 1 process, LAMMPS on 2 MPI ranks split along x. Same law, walls, dt (5e-6 s) and skin (0.4 mm); each
# times STEPS steps after 200 warm-up steps. Prints particle-steps/s for each and the ratios.
# Needs `scripts/install-deps.sh --peers`.
#
# Usage: [ROUNDS=N] bench/peers/run.sh [STEPS [PACKING.csv CYLINDER_RADIUS]]   (default 2000 steps)
#   Without a packing: the shared settled 50,000-grain bed (../shared/bench, cylinder 0.08 m).
#   With one (x,y,z,radius columns; e.g. `gdrag packing prepared.gdck --out bed.csv` of a bed
#   gdrag prepared): that bed, in a cylinder of the given radius on the floor z = 0.
#   ROUNDS (default 1): run the five N times in turn and take the ratios of the medians. On a
#   shared machine one code's rate moves by up to 30 % between minutes; rounds spread that over
#   all four.
set -euo pipefail
steps=${1:-2000}
rounds=${ROUNDS:-1}
if ! [[ $rounds =~ ^[1-9][0-9]*$ ]]; then
  echo "bench/peers/run.sh: ROUNDS must be a positive whole number, not '$rounds'" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
shared=$(cd "$repo/../shared/bench" && pwd)
gdrag=${GDRAG:-$repo/build/release/src/gdrag/cli/gdrag}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
gdrag_bed=()
if [[ $# -ge 3 ]]; then
  packing=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
  radius=$3
  # LIGGGHTS/LAMMPS data file: id type diameter density x y z (EPP, 117 kg/m³).
  awk -F, -v r="$radius" 'NR == 1 { next }
    { n++; line[n] = sprintf("%d 1 %.17g 117 %.17g %.17g %.17g", n, 2 * $4, $1, $2, $3)
      if ($3 + $4 > top) top = $3 + $4 }
    END { print "LIGGGHTS data file: a packing exported by gdrag\n"
          printf "%d atoms\n1 atom types\n\n", n
          printf "%.6g %.6g xlo xhi\n%.6g %.6g ylo yhi\n-0.001 %.6g zlo zhi\n\nAtoms\n\n", \
                 -r - 0.002, r + 0.002, -r - 0.002, r + 0.002, top + 0.05
          for (k = 1; k <= n; k++) print line[k] }' "$packing" > "$work/bed.data"
  gdrag_bed=(--set "bed.from=\"$packing\"" --set "walls[0].radius=$radius")
else
  radius=0.08
  cp "$shared/bed50k.data" "$work/bed.data"
fi
particles=$(awk '/ atoms$/ { print $1; exit }' "$work/bed.data")

rate_from_loop_time() {  # LIGGGHTS/LAMMPS log → particle-steps/s of the last "Loop time"
  local seconds
  seconds=$(grep "^Loop time" "$1" | tail -n 1 | awk '{print $4}')
  awk -v t="$seconds" -v n="$particles" -v s="$steps" 'BEGIN { printf "%.4g", n * s / t }'
}

gdrag_rate() {
  "$gdrag" bench "$here/gdrag-bed50k.toml" "${gdrag_bed[@]}" --steps "$steps" --threads "$1" |
    tail -n 1 | awk '{print $2}'
}

gdrag_ranks_rate() {  # 2 ranks × 1 thread (mpirun as for LAMMPS)
  OMP_NUM_THREADS=1 mpirun --allow-run-as-root --oversubscribe -np 2 "$gdrag" bench \
    "$here/gdrag-bed50k.toml" "${gdrag_bed[@]}" --steps "$steps" --threads 1 |
    tail -n 1 | awk '{print $2}'
}

echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) cores"
echo "bed: $particles grains, cylinder radius $radius m"
bed_inputs() {  # the shared input with this bed's data file and cylinder
  sed "s/bed50k.data/bed.data/; s/zcylinder 0.08/zcylinder $radius/" "$1"
}
bed_inputs "$shared/liggghts-bed50k.in" | sed "s/@STEPS@/$steps/" > "$work/liggghts.in"
bed_inputs "$shared/lammps-bed50k.in" |
  sed "s/^run 2000$/run $steps/; s/^read_data/processors 2 1 1\nread_data/" > "$work/lammps.in"
liggghts_rate() {
  (cd "$work" && liggghts -in liggghts.in -log liggghts.log > /dev/null)
  rate_from_loop_time "$work/liggghts.log"
}
lammps_rate() {
  (cd "$work" && mpirun --allow-run-as-root --oversubscribe -np 2 lmp -in lammps.in -log lammps.log > /dev/null)
  rate_from_loop_time "$work/lammps.log"
}
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }

all_g1=() all_g2=() all_r2=() all_l1=() all_m2=()
for ((round = 1; round <= rounds; round++)); do
  [[ $rounds -gt 1 ]] && echo "round $round of $rounds"
  g1=$(gdrag_rate 1); echo "gdrag    1 thread : $g1 particle-steps/s"
  g2=$(gdrag_rate 2); echo "gdrag    2 threads: $g2 particle-steps/s"
  r2=$(gdrag_ranks_rate); echo "gdrag    2 ranks  : $r2 particle-steps/s"
  l1=$(liggghts_rate); echo "LIGGGHTS 1 process: $l1 particle-steps/s"
  m2=$(lammps_rate); echo "LAMMPS   2 ranks  : $m2 particle-steps/s"
  all_g1+=("$g1") all_g2+=("$g2") all_r2+=("$r2") all_l1+=("$l1") all_m2+=("$m2")
done
if [[ $rounds -gt 1 ]]; then
  g1=$(median "${all_g1[@]}") g2=$(median "${all_g2[@]}") r2=$(median "${all_r2[@]}")
  l1=$(median "${all_l1[@]}") m2=$(median "${all_m2[@]}")
  echo "medians of $rounds rounds: gdrag 1 thread $g1, 2 threads $g2, 2 ranks $r2, LIGGGHTS $l1, LAMMPS $m2"
fi
awk -v g1="$g1" -v g2="$g2" -v r2="$r2" -v l1="$l1" -v m2="$m2" 'BEGIN {
  printf "gdrag 1 thread / LIGGGHTS 1 process: %.2f (aim >= 3)\n", g1 / l1
  printf "gdrag 2 threads / gdrag 1 thread   : %.2f (aim >= 1.8)\n", g2 / g1
  printf "gdrag 2 threads / LAMMPS 2 ranks   : %.2f (aim >= 3)\n", g2 / m2
  printf "gdrag 2 ranks / gdrag 2 threads    : %.2f (aim >= 0.9)\n", r2 / g2
  printf "gdrag 2 ranks / LAMMPS 2 ranks     : %.2f (aim >= 3)\n", r2 / m2
}'
