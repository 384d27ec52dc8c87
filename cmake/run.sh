#!/usr/bin/env bash
# Sets up, builds and starts mirrortrack on the built-in simulated rig:
# the README's first quick-start command. Extra arguments go to mirrortrack.
set -euo pipefail
cd "$(dirname "$0")/.."
bash cmake/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j2
exec ./build/app/mirrortrack "$@"
