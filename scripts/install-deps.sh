#!/usr/bin/env bash
# Installs everything gdrag needs to build, test and plot, from Debian 12's packages.
# `--peers` also installs LIGGGHTS and LAMMPS for the side-by-side benchmark (bench/peers);
# `--sanitizers` clang, its sanitizer runtimes, libFuzzer and OpenMP for scripts/sanitize.sh
# (the asan and fuzz presets).
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config
  libcli11-dev libtomlplusplus-dev libeigen3-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libceres-dev libopencv-dev gnuplot-nox
  pybind11-dev python3-dev python3-numpy python3-pytest python3-venv
  libopenmpi-dev openmpi-bin
)
for option in "$@"; do
  case $option in
    --peers) packages+=(liggghts lammps hyperfine) ;;
    --sanitizers) packages+=(clang libclang-rt-14-dev libfuzzer-14-dev libomp-dev) ;;
    *) echo "install-deps.sh: unknown option '$option' (--peers, --sanitizers)" >&2; exit 2 ;;
  esac
done
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
