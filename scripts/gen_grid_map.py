#!/usr/bin/python3
"""Writes a synthetic Lanelet2 map (OSM XML) of about N lanelets for measuring the map loader:
a grid of four-way crossings 100 m apart, each with a northbound and an eastbound road (approach,
crossing and exit lanelets, 3.5 m wide) and a right turn from the northbound approach into the
eastbound exit: 7 lanelets per crossing.

    /usr/bin/python3 scripts/gen_grid_map.py N OUT.osm
"""
import math
import sys

DEG_PER_M = 1.0 / 111320.0  # near the equator (the projection origin 0, 0)


def main():
    n_lanelets, out = int(sys.argv[1]), sys.argv[2]
    cells = max(1, math.ceil(n_lanelets / 7))
    side = math.ceil(math.sqrt(cells))
    nodes, ways, rels = [], [], []
    node_id = [0]
    ids = {}

    def node(x, y):
        key = (round(x, 3), round(y, 3))
        if key not in ids:
            node_id[0] += 1
            ids[key] = node_id[0]
            nodes.append(f'<node id="{node_id[0]}" lat="{0.001 + y * DEG_PER_M:.9f}" lon="{0.5 + x * DEG_PER_M:.9f}"/>')
        return ids[key]

    def way(points):
        wid = 10_000_000 + len(ways)
        refs = "".join(f'<nd ref="{node(x, y)}"/>' for x, y in points)
        ways.append(f'<way id="{wid}">{refs}<tag k="type" v="line_thin"/><tag k="subtype" v="solid"/></way>')
        return wid

    def lanelet(left, right):
        rid = 20_000_000 + len(rels)
        rels.append(f'<relation id="{rid}"><member type="way" ref="{way(left)}" role="left"/>'
                    f'<member type="way" ref="{way(right)}" role="right"/>'
                    '<tag k="type" v="lanelet"/><tag k="subtype" v="road"/></relation>')

    h = 1.75
    made = 0
    for c in range(cells):
        cx, cy = 100.0 * (c % side), 100.0 * (c // side)
        for y0, y1 in ((-50, -10), (-10, 10), (10, 50)):  # northbound
            lanelet([(cx - h, cy + y0), (cx - h, cy + y1)], [(cx + h, cy + y0), (cx + h, cy + y1)])
        for x0, x1 in ((-50, -10), (-10, 10), (10, 50)):  # eastbound
            lanelet([(cx + x0, cy + h), (cx + x1, cy + h)], [(cx + x0, cy - h), (cx + x1, cy - h)])
        # The right turn: from (cx, cy - 10) heading north to (cx + 10, cy) heading east, a quarter
        # circle about (cx + 10, cy - 10).
        arc = [(i / 8.0) * math.pi / 2 for i in range(9)]
        left = [(cx + 10 - (10 + h) * math.cos(a), cy - 10 + (10 + h) * math.sin(a)) for a in arc]
        right = [(cx + 10 - (10 - h) * math.cos(a), cy - 10 + (10 - h) * math.sin(a)) for a in arc]
        left[0], left[-1] = (cx - h, cy - 10), (cx + 10, cy + h)
        right[0], right[-1] = (cx + h, cy - 10), (cx + 10, cy - h)
        lanelet(left, right)
        made += 7
    with open(out, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<osm version="0.6">\n')
        for part in (nodes, ways, rels):
            f.write("\n".join(part))
            f.write("\n")
        f.write("</osm>\n")
    print(f"{out}: {made} lanelets, {len(nodes)} nodes, {len(ways)} ways, {side} x {side} grid")


if __name__ == "__main__":
    main()
