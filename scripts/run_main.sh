#!/usr/bin/env bash
# Sets everything up and runs the main job on the default scenario; results go to out/main.
# (Until the planner lands, the main job is `ctp paths` on the default intersection.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh release
out="${1:-out/main}"
build/release/ctp paths --out "$out"
echo "main job done: see $out/paths.png"
