#!/usr/bin/env bash
# The replay viewer in a real browser (test Replay.Browser): writes episodes with `ctp simulate`
# and opens their replay.html in Debian's headless Chromium, driven over its DevTools pipe by
# scripts/check_replay_viewer.py: no console error, the slider puts the vehicles where steps.csv
# has them, play, pause and speed work, the screenshot is not blank.
#   bash scripts/check_replay_viewer.sh CTP_BINARY WORK_DIR
# Exit status 77 (the test is reported as skipped) when chromium is absent (scripts/setup.sh
# installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
ctp_bin=$(realpath "$1")
work=$2
if [ ! -x "${CTP_CHROMIUM:-/usr/bin/chromium}" ]; then
  echo "SKIPPED: no ${CTP_CHROMIUM:-/usr/bin/chromium} (Debian's chromium): scripts/setup.sh installs it"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
episodes=()
for scenario in default four_vehicles; do
  "$ctp_bin" simulate "data/scenarios/$scenario.yaml" --iterations 300 --no-figures --out "$work/$scenario" >/dev/null
  episodes+=("$work/$scenario")
done
# On a real map when the INTERACTION data is there (lanelet roads instead of parametric arms).
data="${CTP_DATA_DIR:-../shared/data}"
if [ -d "$data/interaction_trajgen" ]; then
  CTP_DATA_DIR=$(realpath "$data") "$ctp_bin" simulate data/scenarios/maps/ma_going_straight.yaml --iterations 300 --no-figures \
    --out "$work/ma_going_straight" >/dev/null
  episodes+=("$work/ma_going_straight")
else
  echo "check_replay_viewer: no INTERACTION data (set CTP_DATA_DIR): the map episode is not checked"
fi
/usr/bin/python3 scripts/check_replay_viewer.py "${episodes[@]}"
