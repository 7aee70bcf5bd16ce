#!/usr/bin/env bash
# Installs the Debian packages the project builds and tests with. Idempotent: packages already
# present are left alone, so a second run does nothing but check. Works as root or through sudo.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libsundials-dev libgsl-dev libhdf5-dev hdf5-tools
  libgtest-dev libgmock-dev librapidcheck-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libpng-dev zlib1g-dev gnuplot-nox xz-utils
  python3-h5py python3-numpy python3-matplotlib  # python/tumbler_io.py, for /usr/bin/python3
)
# Optional: the peer codes for the side-by-side benchmarks (`--peers`); clang and libFuzzer for
# the fuzz preset (`--fuzz`, tests/fuzz/README.md); a single-node Slurm and munge for the sweep
# tests against a real scheduler (`--slurm`, tests/slurm/cluster.sh; no service is enabled or
# configured in /etc: the cluster runs from a temporary folder).
for arg in "$@"; do
  case $arg in
    --peers) packages+=(lammps openmpi-bin) ;;
    --fuzz) packages+=(clang-14 libclang-rt-14-dev libomp-14-dev) ;;
    --slurm) packages+=(slurmctld slurmd slurm-client munge) ;;
    *) echo "setup: unknown option $arg (known: --peers, --fuzz, --slurm)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
