#!/usr/bin/env bash
# Sets up, builds and runs the main job on its default case.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release
mkdir -p out
./build/release/app/tumbler run cases/quick-smooth.toml --out out/quick-smooth.h5 --force
