"""ctp: critical-turning-point left turns at unsignalized intersections, from Python.

The C++ library behind the ``ctp`` command, for Debian's /usr/bin/python3 (docs/interop.md):

* geometry: ``Intersection()`` (the default), ``load_intersection(file)``,
  ``load_map_movement(osm_file, movement)``; ``Intersection.turn_paths()`` gives the critical zone,
  the CTPs and the candidate and baseline paths; points and sampled paths are numpy arrays.
* the planner on your own simulator's observations: ``Planner(intersection)`` or
  ``Planner.from_scenario(load_scenario(file))``; ``planner.step(ego_s_m, ego_v_mps, ego_path,
  [Vehicle(...), ...])`` returns a ``PlannerDecision`` (acceleration, turn, path, ``beliefs`` (n, 3),
  ``root_actions`` (n, 4)).
* whole runs: ``run_scenario(scenario)`` gives an ``Episode`` (metrics, steps as columns,
  decisions); ``load_sweep(file).run(out_dir)`` and ``.run_episode(k)`` give episodes.csv's rows.

Bad input raises ``InputError`` (a ValueError) naming the file, line or field and what was expected,
as the command line's messages do.
"""

from ._ctp import (  # noqa: F401  (the public names)
    ConflictRegion,
    CriticalZone,
    Ctp,
    Decision,
    EgoPath,
    Episode,
    Error,
    GeometryError,
    InputError,
    Intersection,
    Path,
    Planner,
    PlannerDecision,
    Route,
    Scenario,
    Sweep,
    TurnPaths,
    Vehicle,
    load_intersection,
    load_map_movement,
    load_scenario,
    load_sweep,
    read_episodes,
    run_scenario,
    scenario_from_dict,
)

__all__ = [name for name in dir() if not name.startswith("_")]
