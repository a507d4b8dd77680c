"""Whole runs from Python give what the command line gives: a scenario's steps, a sweep's rows."""
import csv
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import ctp


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_run_scenario_matches_ctp_simulate(root, ctp_binary, tmp_path):
    path = str(root / "data/scenarios/default.yaml")
    out = tmp_path / "sim"
    subprocess.run([ctp_binary, "simulate", path, "--iterations", "200", "--no-figures", "--out", str(out)], check=True,
                   capture_output=True)
    rows = read_csv(out / "steps.csv")
    episode = ctp.run_scenario(ctp.load_scenario(path), iterations=200)
    steps = episode.steps
    assert len(steps["t_s"]) == len(rows)
    for col in ("ego_x_m", "ego_s_m", "ego_v_mps", "ego_a_mps2", "o0_x_m", "o0_p_straight"):
        assert np.allclose(steps[col], [float(r[col]) for r in rows], atol=6e-4), col
    assert steps["o0_intention"][0] == rows[0]["o0_intention"]
    assert episode.metrics["outcome"] == "goal"
    # The comfort measures, as summary.json's comfort section gives them.
    summary = json.loads((out / "summary.json").read_text())
    for k in ("comfortable", "lon_accel_min_mps2", "lon_jerk_max_mps3", "yaw_accel_max_rps2"):
        assert episode.metrics[k] == pytest.approx(summary["comfort"][k]), k
    assert episode.metrics["comfort_violation"] == summary["comfort"]["first_violation"]
    assert len(episode.decisions) == len(rows)
    assert len(episode.decisions[0].root_actions) > 0


def test_scenarios_from_dicts_and_their_errors(root):
    s = ctp.scenario_from_dict({"name": "mine", "intersection": "../intersections/default.yaml",
                                "oncoming": [{"approach": "north", "intention": "left"}],
                                "planner": {"budget": {"iterations": 100}}}, base_dir=str(root / "data/scenarios"))
    assert s.name == "mine" and s.budget == (100, 0.0)
    assert s.to_dict()["oncoming"][0]["intention"] == "left"
    with pytest.raises(ctp.InputError, match="speed_mps"):
        ctp.scenario_from_dict({"oncoming": [{"speed_mps": -3}]})


def test_sweep_episodes_and_shards_match_ctp_sweep(root, ctp_binary, tmp_path):
    path = str(root / "data/sweeps/paper.yaml")
    sweep = ctp.load_sweep(path)
    assert sweep.num_episodes == 180 and sweep.planners == ["ctp_abt", "baseline_abt"]
    sweep.set_budget(iterations=100)
    row, episode = sweep.run_episode(3)
    printed = subprocess.run([ctp_binary, "sweep", path, "--episode", "3", "--iterations", "100"], check=True,
                             capture_output=True, text=True).stdout.splitlines()
    cli = dict(zip(printed[0].split(","), printed[1].split(",")))
    for k in ("episode", "planner", "seed", "outcome", "time_to_pass_s", "path", "min_distance_m"):
        assert str(row[k]) == cli[k] or float(row[k]) == float(cli[k]), k
    assert episode.metrics["outcome"] == row["outcome"]
    rows = sweep.run(str(tmp_path / "shard"), jobs=2, shard=0, shards=60)
    assert sorted(r["episode"] for r in rows) == [0, 60, 120]  # in the order they finished
    assert rows == ctp.read_episodes(str(tmp_path / "shard" / "episodes.csv"))


def test_the_example_script_reaches_the_goal(root):
    env = dict(os.environ)
    run = subprocess.run([sys.executable, str(root / "examples/python/left_turn.py"), "--quiet"], capture_output=True, text=True,
                         env=env, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "goal reached via ctp" in run.stdout
