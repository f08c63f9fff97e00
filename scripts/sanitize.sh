#!/usr/bin/env bash
# The sanitizer checks CI runs: the default test suite built with AddressSanitizer and UBSan
# (the `asan` preset: clang -O1), then a short libFuzzer run of every reader of outside data
# from the committed seeds and regressions (the same build makes the fuzz targets). Needs
# `scripts/install-deps.sh --sanitizers`.
#
# Usage: scripts/sanitize.sh [SECONDS_PER_TARGET]   (default 30)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
if ! [[ $seconds =~ ^[1-9][0-9]*$ ]]; then
  echo "scripts/sanitize.sh: SECONDS_PER_TARGET must be a positive whole number, not '$seconds'" >&2
  exit 2
fi
start=$SECONDS
cmake --preset asan && cmake --build --preset asan
echo "sanitize: asan build done after $((SECONDS - start)) s"
# The asan test preset sets the sanitizers' options: any report, a leak included, fails the
# test that made it.
ctest --preset asan
echo "sanitize: asan suite done after $((SECONDS - start)) s"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
repo=$(pwd)
for target in config trajectory metawear packing snapshot checkpoint; do
  # libFuzzer grows the first folder: a copy of the seeds; the regressions are only read.
  mkdir -p "$work/$target"
  cp tests/fuzz/corpus/"$target"/* "$work/$target/"
  inputs=("$work/$target")
  if [[ -d tests/fuzz/regressions/$target ]]; then inputs+=("$repo/tests/fuzz/regressions/$target"); fi
  status=0
  # A fixed seed: every CI run walks the same mutations (as far as its time allows), so a
  # finding is reproducible and CI does not fail by chance; long exploratory runs vary the seed.
  (cd "$work" && "$repo/build/asan/tests/fuzz/fuzz_$target" "${inputs[@]}" -seed=1 \
    -max_total_time="$seconds" -rss_limit_mb=4096 -print_final_stats=1 > "$work/$target.log" 2>&1) ||
    status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$target.log")
  if ((status != 0)); then
    grep -E "ERROR|SUMMARY|Test unit written" "$work/$target.log" >&2 || tail -20 "$work/$target.log" >&2
    echo "sanitize: fuzz_$target found an input that breaks it (exit $status); see above" >&2
    exit 1
  fi
  echo "sanitize: fuzz_$target ran ${seconds} s, ${runs:-?} inputs, nothing found"
done
echo "sanitize: all done after $((SECONDS - start)) s"
