#!/usr/bin/env bash
# Side-by-side throughput on the shared settled 50,000-grain bed (../shared/bench): gdrag on 1 and
# 2 threads, LIGGGHTS 3.8 on 1 process, LAMMPS on 2 MPI ranks split along x. Same law, walls,
# dt (5e-6 s) and skin (0.4 mm); each times STEPS steps after 200 warm-up steps.
# Prints particle-steps/s for each and the ratios. Needs `scripts/install-deps.sh --peers`.
# Usage: bench/peers/run.sh [STEPS]   (default 2000)
set -euo pipefail
steps=${1:-2000}
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
shared=$(cd "$repo/../shared/bench" && pwd)
gdrag=${GDRAG:-$repo/build/release/src/gdrag/cli/gdrag}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$shared/bed50k.data" "$work/"
particles=50000

rate_from_loop_time() {  # LIGGGHTS/LAMMPS log → particle-steps/s of the last "Loop time"
  local seconds
  seconds=$(grep "^Loop time" "$1" | tail -n 1 | awk '{print $4}')
  awk -v t="$seconds" -v n="$particles" -v s="$steps" 'BEGIN { printf "%.4g", n * s / t }'
}

gdrag_rate() {
  "$gdrag" bench "$here/gdrag-bed50k.toml" --steps "$steps" --threads "$1" | tail -n 1 | awk '{print $2}'
}

echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) cores"
g1=$(gdrag_rate 1); echo "gdrag    1 thread : $g1 particle-steps/s"
g2=$(gdrag_rate 2); echo "gdrag    2 threads: $g2 particle-steps/s"
sed "s/@STEPS@/$steps/" "$shared/liggghts-bed50k.in" > "$work/liggghts.in"
(cd "$work" && liggghts -in liggghts.in -log liggghts.log > /dev/null)
l1=$(rate_from_loop_time "$work/liggghts.log"); echo "LIGGGHTS 1 process: $l1 particle-steps/s"
sed "s/^run 2000$/run $steps/; s/^read_data/processors 2 1 1\nread_data/" "$shared/lammps-bed50k.in" > "$work/lammps.in"
(cd "$work" && mpirun --allow-run-as-root --oversubscribe -np 2 lmp -in lammps.in -log lammps.log > /dev/null)
m2=$(rate_from_loop_time "$work/lammps.log"); echo "LAMMPS   2 ranks  : $m2 particle-steps/s"
awk -v g1="$g1" -v g2="$g2" -v l1="$l1" -v m2="$m2" 'BEGIN {
  printf "gdrag 1 thread / LIGGGHTS 1 process: %.2f (aim >= 3)\n", g1 / l1
  printf "gdrag 2 threads / gdrag 1 thread   : %.2f (aim >= 1.8)\n", g2 / g1
  printf "gdrag 2 threads / LAMMPS 2 ranks   : %.2f (aim >= 3)\n", g2 / m2
}'
