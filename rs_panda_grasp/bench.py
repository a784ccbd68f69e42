"""Environment throughput, measured in one run against the physics bound and stock robosuite.

    python -m rs_panda_grasp.bench [--steps 6000] [--repeats 3] [--tasks PandaGraspCube ...] [--json out.json]

Rows (all one process, random actions in [-1, 1], episodes of 600 steps with resets):
* each task through ``gymnasium.make`` and the episode-statistics wrapper (what training steps),
  beside the raw physics bound of that task's own compiled model (``mj_step`` x 2 per env step,
  no Python work); each task is checked against 80% of the nominal cube's rate;
* the nominal cube through robosuite's ``env.step`` (observation dicts via observables);
* the nominal cube through robosuite's generic ``Robot.control`` path (``lean_step=False``);
* robosuite's stock Lift, OSC_POSE, control_freq 250, hard_reset=False.

Every row is the best of ``--repeats`` interleaved rounds: on a shared machine, load from other
processes only ever slows a round down, so the best round is the fairest comparison.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable

import mujoco
import numpy as np

#: Every task must run at least this fraction of the nominal cube's rate (issue 3, section 7).
FLOOR = 0.8
#: Env steps per measurement and interleaved rounds, unless asked otherwise.
DEFAULT_STEPS, DEFAULT_REPEATS = 6000, 3


def _rate(step: Callable[[], None], reset: Callable[[], None], steps: int, horizon: int = 600) -> float:
    reset()
    for _ in range(50):  # warm-up
        step()
    reset()
    n_since_reset = 0
    t0 = time.perf_counter()
    for _ in range(steps):
        if n_since_reset >= horizon:
            reset()
            n_since_reset = 0
        step()
        n_since_reset += 1
    return steps / (time.perf_counter() - t0)


def task_meter(name: str, mode: str = "gym", seed: int = 0) -> Callable[[int], float]:
    """Build a task once; the returned function measures its rate over a number of steps.

    ``gym``: through ``gymnasium.make`` plus the episode statistics wrapper, exactly what training
    steps; ``dict``: robosuite's ``env.step`` with observation dicts; ``robot_control``: robosuite's
    generic ``Robot.control`` path (``lean_step=False``).
    """
    import gymnasium
    import robosuite

    import rs_panda_grasp  # noqa: F401
    from rs_panda_grasp.tasks.state import ACTION_DIM
    from rs_panda_grasp.training.envs import EpisodeStats

    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1, 1, size=(1024, ACTION_DIM)).astype(np.float32)
    i = [0]
    if mode == "gym":
        genv = EpisodeStats(gymnasium.make(f"rs_panda_grasp/{name}-v0", disable_env_checker=True).unwrapped)
        genv.reset(seed=seed)

        def step():
            genv.step(actions[i[0] % 1024])
            i[0] += 1

        return lambda steps: _rate(step, lambda: genv.reset(), steps)
    env = robosuite.make(name, robots="Panda", lean_step=(mode != "robot_control"), seed=seed)

    def step_dict():
        env.step(actions[i[0] % 1024])
        i[0] += 1

    return lambda steps: _rate(step_dict, env.reset, steps)


def raw_meter(name: str = "PandaGraspCube") -> Callable[[int], float]:
    """The physics bound of a task's own compiled model: ``mj_step`` x substeps, no Python work."""
    import robosuite

    import rs_panda_grasp  # noqa: F401

    env = robosuite.make(name, robots="Panda")
    env.reset()
    m, d = env.sim.model._model, env.sim.data._data
    substeps = env.n_substeps

    def measure(steps: int) -> float:
        t0 = time.perf_counter()
        for _ in range(steps):
            for _ in range(substeps):
                mujoco.mj_step(m, d)
        return steps / (time.perf_counter() - t0)

    return measure


def bench_stock_lift(steps: int, seed: int = 0) -> float:
    import robosuite

    env = robosuite.make(
        "Lift",
        robots="Panda",
        has_renderer=False,
        has_offscreen_renderer=False,
        use_camera_obs=False,
        control_freq=250,
        hard_reset=False,
        horizon=10**9,
    )
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1, 1, size=(1024, env.action_dim))
    i = [0]

    def step():
        env.step(actions[i[0] % 1024])
        i[0] += 1

    return _rate(step, env.reset, steps)


def run(steps: int, tasks: list[str], repeats: int = 3) -> dict:
    """Every row, best of ``repeats`` interleaved rounds (each task's gym path beside its own bound)."""
    if steps < 1 or repeats < 1:
        raise ValueError(f"steps and repeats must be >= 1, got steps={steps}, repeats={repeats}")
    results: dict[str, float] = {}
    meters: dict[str, Callable[[int], float]] = {}
    for name in tasks:
        meters[f"{name} (gym path)"] = task_meter(name, "gym")
        meters[f"{name} (raw mj_step bound)"] = raw_meter(name)
    meters["PandaGraspCube (robosuite env.step, obs dict)"] = task_meter("PandaGraspCube", "dict")
    meters["PandaGraspCube (Robot.control path)"] = task_meter("PandaGraspCube", "robot_control")
    for _ in range(repeats):
        for key, meter in meters.items():
            results[key] = max(results.get(key, 0.0), meter(steps))
    results["stock Lift OSC_POSE"] = max(bench_stock_lift(max(steps // 3, 600)) for _ in range(repeats))
    return results


def main(argv: list[str] | None = None) -> int:
    from rs_panda_grasp.files import atomic_write_json, output_file
    from rs_panda_grasp.policies import count_argument
    from rs_panda_grasp.tasks import TASKS

    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.bench", description=__doc__.split("\n")[0])

    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    parser.add_argument("--steps", type=count_argument, default=DEFAULT_STEPS, help=f"env steps per measurement (default {DEFAULT_STEPS})")
    parser.add_argument("--repeats", type=count_argument, default=DEFAULT_REPEATS,
                        help=f"interleaved rounds over the tasks, the best kept (default {DEFAULT_REPEATS})")
    parser.add_argument("--tasks", nargs="+", default=list(TASKS), choices=list(TASKS), metavar="TASK",
                        help=f"tasks to measure (default: all: {', '.join(TASKS)})")
    parser.add_argument("--json", type=output_file, help="also write the results to this JSON file (checked before measuring)")
    args = parser.parse_args(argv)
    results = run(args.steps, args.tasks, args.repeats)
    nominal = results.get("PandaGraspCube (gym path)")
    lift = results["stock Lift OSC_POSE"]
    print(f"{'setup':<52} {'env steps/s':>12} {'x stock Lift':>13} {'% of own bound':>15} {'% of cube':>10}")
    for name, rate in results.items():
        bound = results.get(name.replace("(gym path)", "(raw mj_step bound)")) if name.endswith("(gym path)") else None
        rel = f"{100 * rate / nominal:9.0f}%" if nominal and name.endswith("(gym path)") else ""
        own = f"{100 * rate / bound:14.0f}%" if bound else " " * 15
        print(f"{name:<52} {rate:12.0f} {rate / lift:13.2f} {own} {rel}")
    if nominal:
        slow = [k for k in results if k.endswith("(gym path)") and results[k] < FLOOR * nominal]
        verdict = "every task" if not slow else "BELOW: " + ", ".join(slow)
        print(f"{verdict} at >= {FLOOR:.0%} of the nominal cube's gym-path rate")
    if args.json:
        atomic_write_json(args.json, results, make_parents=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
