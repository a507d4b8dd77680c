#!/usr/bin/env bash
# Sets everything up and runs the main job: a closed-loop left turn on the default scenario
# (data/scenarios/default.yaml, the going-straight traffic of the paper's Fig. 5 (c), on the default
# planner: the comfort profile) with its figures, and the high-level planner's paths of the default
# intersection. Results go to out/main.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh release
out="${1:-out/main}"
build/release/ctp paths --out "$out/paths"
build/release/ctp simulate data/scenarios/default.yaml --out "$out"
echo "main job done: see $out/replay.html (open in a browser), $out/trajectory.png, $out/belief.png, $out/speed.png and $out/paths/paths.png"
