"""The planner stepped on observations made in Python: decisions, beliefs, root action values."""
import threading

import numpy as np
import pytest

import ctp


def oncoming(x, s_m, speed_mps=8.0, vehicle_id=7):
    route = x.route("north", 0, "straight").path
    return ctp.Vehicle(id=vehicle_id, approach="north", lane=0, position=route.point_at(s_m), speed_mps=speed_mps)


def drive(planner, x, steps=4, iterations=300):
    """A few decisions with the ego moving as commanded; returns (accel, turn, root value) per step."""
    out = []
    ego_s, ego_v, path = -20.0, 6.0, -1
    for k in range(steps):
        d = planner.step(ego_s, ego_v, path, [oncoming(x, -28.0 + 4.0 * k)], iterations=iterations)
        out.append((d.accel_mps2, d.turn, d.root_value))
        path = d.path if path < 0 else path
        ego_s += ego_v * planner.decision_step_s
        ego_v = max(0.0, ego_v + d.accel_mps2 * planner.decision_step_s)
    return out


def test_a_decision_has_a_belief_per_vehicle_and_its_root_action_values():
    x = ctp.Intersection()
    planner = ctp.Planner(x, seed=3)
    d = planner.step(-20.0, 6.0, -1, [oncoming(x, -28.0)], iterations=400)
    assert isinstance(d, ctp.PlannerDecision)
    assert d.vehicle_ids == [7]
    assert d.beliefs.shape == (1, 3)
    assert d.beliefs.sum() == pytest.approx(1.0)
    assert np.array_equal(d.belief(7), d.beliefs[0])
    roots = d.root_actions
    assert roots.ndim == 2 and roots.shape[1] == 4 and len(roots) > 1
    assert 0 < roots[:, 2].sum() <= 400
    assert d.iterations == 400
    searched = [(a, t) for a, t, _, _ in roots]
    assert (d.search_accel_mps2, float(d.search_turn)) in searched
    with pytest.raises(ctp.InputError, match="no vehicle with id 8"):
        d.belief(8)


def test_the_same_seed_and_budget_give_the_same_decisions():
    x = ctp.Intersection()
    assert drive(ctp.Planner(x, seed=5), x) == drive(ctp.Planner(x, seed=5), x)


def test_parameters_come_as_a_scenario_files_planner_section():
    x = ctp.Intersection()
    p = ctp.Planner(x, {"solver": "pomcp", "paths": "baseline", "budget": {"iterations": 50}})
    assert p.params()["solver"] == "pomcp"
    assert [e.name for e in p.paths] == ["baseline"]
    assert p.budget == (50, 0.0)
    assert p.step(-20.0, 6.0).iterations == 50
    with pytest.raises(ctp.InputError, match="solver"):
        ctp.Planner(x, {"solver": "magic"})
    with pytest.raises(ctp.InputError, match="step_s"):
        ctp.Planner(x, {"model": {"step_s": -1}})


def test_a_planner_from_a_scenario_file(root):
    scenario = ctp.load_scenario(str(root / "data/scenarios/default.yaml"))
    planner = ctp.Planner.from_scenario(scenario)
    assert planner.budget == scenario.budget
    assert [e.name for e in planner.paths] == ["ctp1", "ctp2", "ctp3", "ctp4"]  # the road-geometry path first
    assert planner.paths[0].goal_s_m > planner.paths[0].exit_s_m > planner.paths[0].turn_s_m


def test_searches_run_side_by_side_in_threads():
    # step releases the GIL: two planners in two threads finish, each with its own result.
    x = ctp.Intersection()
    results = {}

    def run(seed):
        results[seed] = drive(ctp.Planner(x, seed=seed), x, steps=2, iterations=200)

    threads = [threading.Thread(target=run, args=(s,)) for s in (1, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results[1] == drive(ctp.Planner(x, seed=1), x, steps=2, iterations=200)
    assert len(results[2]) == 2
