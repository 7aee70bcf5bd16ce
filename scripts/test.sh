#!/usr/bin/env bash
# Sets up, builds and runs every test tier the default run includes (fast + verify), then the
# fast tier again under AddressSanitizer + UndefinedBehaviorSanitizer. Long studies: ctest -L long.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release
ctest --preset release
cmake --preset sanitize
cmake --build --preset sanitize
ctest --preset sanitize
