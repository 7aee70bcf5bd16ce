#!/usr/bin/env bash
# Sets up, builds and runs the main job on its default case.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release
./build/release/app/tumbler verify contact
