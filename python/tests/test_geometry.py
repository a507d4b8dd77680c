"""The high level from Python: intersections, critical zone, CTPs, paths and routes as arrays."""
import numpy as np
import pytest

import ctp


def test_the_default_intersection_has_the_documented_zone_and_ctps():
    tp = ctp.Intersection().turn_paths()
    assert tp.zone.L_m == pytest.approx(12.75)
    # The road-geometry path (c = 0) first, then the CTPs at 0.2, 0.4, 0.6 L; each arc between 3 m
    # clothoid transitions (the last shortened to keep the 4.5 m minimum radius).
    assert [c.distance_m for c in tp.ctps] == pytest.approx([0.0, 2.55, 5.10, 7.65])
    assert [c.radius_m for c in tp.ctps] == pytest.approx([11.22, 8.66, 6.33, 4.50], abs=0.005)
    assert tp.baseline_radius_m == pytest.approx(11.22, abs=0.005)  # the quarter circle between its transitions
    assert tp.zone.polygon.shape == (5, 2)
    assert tp.zone.A.shape == (2,)


def test_paths_sample_as_arrays_and_end_at_the_goal():
    tp = ctp.Intersection().turn_paths()
    for path in tp.candidates + [tp.baseline]:
        samples = path.sample(0.5)
        assert samples.ndim == 2 and samples.shape[1] == 4
        assert samples[0, 0] == 0.0 and samples[-1, 0] == pytest.approx(path.length_m)
        assert np.all(np.diff(samples[:, 0]) > 0)
        assert np.allclose(samples[-1, 1:3], tp.goal, atol=1e-6)
        s, d = path.to_frenet(path.point_at(3.0))
        assert s == pytest.approx(3.0, abs=1e-6) and d == pytest.approx(0.0, abs=1e-6)


def test_routes_and_their_conflicts_with_the_ego_paths():
    x = ctp.Intersection()
    route = x.route("north", 0, "straight")
    assert route.approach == "north" and route.exit_arm == "south"
    start = route.path.point_at(0.0)
    assert start[1] > 0  # the north arm's stop line
    regions = x.conflicts(x.turn_paths().candidates[0], route.path)
    assert regions and all(r.ego_s_m[0] <= r.ego_s_m[1] for r in regions)
    assert {(r.approach, r.intention) for r in x.routes()} >= {("north", "straight"), ("north", "left"), ("north", "right")}


def test_intersection_files_and_their_errors(root, tmp_path):
    x = ctp.load_intersection(str(root / "data/intersections/left_hand.yaml"))
    assert x.traffic == "left" and not x.is_map
    assert x.road_surfaces().shape[1:] == (4, 2)
    assert x.markings()
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\narms: {north: {lane_widht_m: 3}}\n")
    with pytest.raises(ctp.InputError, match=r"bad.yaml:2.*lane_widht_m"):
        ctp.load_intersection(str(bad))
    with pytest.raises(ctp.InputError, match="approach"):
        ctp.Intersection().route("up", 0, "straight")


def test_a_map_movement(ma_map):
    x = ctp.load_map_movement(str(ma_map), "S>E")
    assert x.is_map
    assert x.turn_paths().zone.L_m > 5.0
    assert x.road_surfaces().shape[0] > 10
    with pytest.raises(ctp.InputError, match="Q>Z"):
        ctp.load_map_movement(str(ma_map), "Q>Z")
