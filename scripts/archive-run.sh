#!/usr/bin/env bash
# Copies a finished impact run into a folder small enough to keep under version control:
# run.json, summary.json, trajectory.json and (from gdrag calibrate) outcome.json as they are,
# trajectory.csv with every EVERY-th row (and the last), and FIT.json from `gdrag fit` of that trajectory, so that `gdrag summarize`
# over the archived folders gives the table that is archived with them. The rows are thinned
# evenly: a denser start would weigh the fit towards it (keeping the first 30 ms whole moved
# the full-scale case's C_gd by 1.2 %). Every 2nd row of 1e-4 s moves C_gd by < 1e-4 and the
# force peak by 2 % (its 2 ms average then holds 10 samples instead of 20); every 5th row moves
# the peak by 20 %. Absolute paths under the repository (or under ROOT) become relative to it.
#
#   scripts/archive-run.sh RUN_DIR DEST_DIR [EVERY=2]
#   GDRAG=path/to/gdrag ROOT=/some/prefix scripts/archive-run.sh ...
set -euo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: $0 RUN_DIR DEST_DIR [EVERY=2]" >&2
  exit 2
fi
run=$1 dest=$2 every=${3:-2}
here=$(cd "$(dirname "$0")/.." && pwd)
gdrag=$(realpath "${GDRAG:-$here/build/release/src/gdrag/cli/gdrag}")
root=${ROOT:-$here}
for f in trajectory.csv trajectory.json summary.json; do
  [[ -f $run/$f ]] || { echo "$0: $run/$f is missing (is the run finished?)" >&2; exit 1; }
done
tmp=$(mktemp -d "${dest%/}.tmp.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

relative() { sed -e "s|$root/||g" "$1" > "$2"; }
for f in run.json summary.json trajectory.json outcome.json; do
  [[ -f $run/$f ]] && relative "$run/$f" "$tmp/$f"
done
awk -v every="$every" '
  NR == 1 || (NR - 2) % every == 0 { print; printed = NR }
  { last = $0 }
  END { if (printed != NR) print last }
' "$run/trajectory.csv" > "$tmp/trajectory.csv"
(cd "$tmp" && "$gdrag" fit trajectory.csv --out FIT.json > fit.txt)
rm -rf "$dest"
mv "$tmp" "$dest"
trap - EXIT
echo "$dest: $(($(wc -l < "$dest/trajectory.csv") - 1)) of $(($(wc -l < "$run/trajectory.csv") - 1)) rows"
