#!/usr/bin/env bash
# Measures the map loader (load the Lanelet2 map, find its junctions and left-turn movements, check
# the first movement) on synthetic grid maps of N lanelets (scripts/gen_grid_map.py): wall time and
# peak memory of `ctp paths --map`, one line per size. A benchmark, not a test. The grid's crossing
# lanelets make a movement that the direction check refuses (exit 2, after the load and the search,
# which are what is measured); any other failure is reported as one.
# The 200,000-lanelet grid is estimated above the loader's default 1,000 MB limit
# (maps::kMaxMapParseBytes), so the script allows more (CTP_MAP_MEMORY_MB, default here 4000).
#   bash scripts/bench_map_loader.sh [CTP_BINARY] [N...]     (default: build/release/ctp 2000 20000 200000)
set -euo pipefail
export CTP_MAP_MEMORY_MB="${CTP_MAP_MEMORY_MB:-4000}"
cd "$(dirname "$0")/.."
ctp="${1:-build/release/ctp}"
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(2000 20000 200000)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for n in "${sizes[@]}"; do
  /usr/bin/python3 scripts/gen_grid_map.py "$n" "$tmp/grid_$n.osm" >"$tmp/grid_$n.txt"
  /usr/bin/time -f "%e %M" -o "$tmp/time" "$ctp" paths --map "$tmp/grid_$n.osm" --min-turn-radius 2 --out "$tmp/out_$n" \
    >"$tmp/stdout" 2>"$tmp/stderr" || grep -q "is refused: the map's lanelets do not lead" "$tmp/stderr" ||
    { echo "N=$n: ctp failed: $(head -c 300 "$tmp/stderr")"; continue; }
  read -r secs kb < <(tail -1 "$tmp/time")  # after "Command exited with non-zero status 2"
  printf "N=%-7s lanelets: %s  %8.2f s  %6d MB peak  (%s bytes of OSM)\n" "$n" \
    "$(grep -o '[0-9]* lanelets' "$tmp/grid_$n.txt" | head -1 | cut -d' ' -f1)" "$secs" $((kb / 1024)) "$(stat -c %s "$tmp/grid_$n.osm")"
done
