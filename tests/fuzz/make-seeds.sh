#!/usr/bin/env bash
# Writes the seed corpora of tests/fuzz/corpus/TARGET from the repository's examples and a tiny
# impact that gdrag prepares here (its checkpoint, snapshot and trajectory). Seeds are small so
# that the fuzzer mutates them fast. Run from anywhere: tests/fuzz/make-seeds.sh [GDRAG]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
gdrag=${1:-$repo/build/release/src/gdrag/cli/gdrag}
corpus=$here/corpus
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$corpus"/{config,trajectory,metawear,packing,snapshot,checkpoint}

# A 40-grain bed, relaxed and hit for 2 ms, with one snapshot.
sed -e 's/^count = 300/count = 40/' -e 's/^duration = 0.01/duration = 0.002/' \
  -e 's/^\[output\]/[output]\nsnapshot_interval = 0.002/' \
  "$repo/tests/scenario/data/layout3/impact.toml" > "$work/tiny.toml"
"$gdrag" run "$work/tiny.toml" --out "$work/run" --threads 1 --quiet > /dev/null

cp "$work/tiny.toml" "$corpus/config/impact.toml"
cp "$repo/examples/demo.toml" "$corpus/config/demo.toml"
cat > "$corpus/config/particles.toml" << 'TOML'
[simulation]
dt = 1e-6
duration = 1e-4
[gravity]
vector = [0, 0, -9.81]
[[materials]]
name = "m"
density = 1000
youngs_modulus = 1e7
poisson_ratio = 0.3
restitution = 0.5
friction = 0.5
[[particles]]
radius = 0.001
position = [0, 0, 0.01]
velocity = [0, 0, -1]
material = "m"
[[walls]]
type = "plane"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "m"
TOML

head -n 40 "$work/run/trajectory.csv" > "$work/t.csv"
{ cat "$work/t.csv"; printf '\0'; cat "$work/run/trajectory.json"; } > "$corpus/trajectory/with-sidecar"
printf 'time,z,vz\n0,0.1,-1.5\n0.001,0.0985,-1.49\n0.002,0.097,-1.48\n' > "$corpus/trajectory/z-only"

{ printf '0'; head -n 200 "$repo/examples/imu/accelerometer.csv"; } > "$corpus/metawear/accelerometer"
{ printf '1'; head -n 200 "$repo/examples/imu/gyroscope.csv"; } > "$corpus/metawear/gyroscope"

"$gdrag" packing "$work/run/relaxed.gdck" --out "$work/bed.csv" > /dev/null
head -n 20 "$work/bed.csv" > "$corpus/packing/bed"

{ printf 'v'; cat "$work/run/snapshots/impact_00000.vtp"; } > "$corpus/snapshot/vtp"
{ printf 'c'; head -n 10 "$work/bed.csv"; } > "$corpus/snapshot/csv"

cp "$work/run/relaxed.gdck" "$corpus/checkpoint/relaxed.gdck"
echo "wrote $(find "$corpus" -type f | wc -l) seeds to $corpus"
