"""Record reference trajectories of every scene (run once, before a change to the step path).

    python tests/record_trajectories.py            -> tests/data/trajectories.npz (every scene)
    python tests/record_trajectories.py TASK ...   -> adds or replaces only these scenes' recordings

Each scene runs from a seeded, randomised start (object_xy_range, joint_noise) with seeded random
actions for STEPS steps through the gym front end; per step it stores the state vector, reward,
qpos and qvel. ``test_recorded_trajectories.py`` replays the same actions and demands the same
numbers to 1e-9, so a faster step path is proven to compute what the recorded one did.
"""

from __future__ import annotations

import pathlib

import numpy as np

STEPS = 300
SEED = 7
OPTIONS = {"object_xy_range": [0.03, 0.03], "joint_noise": 0.02}
PATH = pathlib.Path(__file__).parent / "data" / "trajectories.npz"


def actions(seed: int = SEED, steps: int = STEPS) -> np.ndarray:
    """Random actions biased to close the gripper half the time, so contacts occur."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(-1.0, 1.0, size=(steps, 8))
    a[: steps // 2, 7] = -1.0
    a[steps // 2 :, 7] = 1.0
    return a


def rollout(task: str, acts: np.ndarray) -> dict[str, np.ndarray]:
    from rs_panda_grasp.gym_env import GraspGymEnv

    env = GraspGymEnv(task=task, **OPTIONS)
    obs, _ = env.reset(seed=SEED)
    d = env.env._mj_data
    out: dict[str, list] = {"obs": [obs.copy()], "reward": [], "qpos": [d.qpos.copy()], "qvel": [d.qvel.copy()]}
    for a in acts:
        obs, reward, terminated, truncated, _ = env.step(a)
        out["obs"].append(obs.copy())
        out["reward"].append(reward)
        out["qpos"].append(d.qpos.copy())
        out["qvel"].append(d.qvel.copy())
    env.close()
    return {k: np.array(v) for k, v in out.items()}


def main(tasks: list[str]) -> None:
    """Record ``tasks`` (all of them if empty); naming tasks keeps every other scene's recording as it was."""
    import rs_panda_grasp  # noqa: F401
    from rs_panda_grasp.tasks import TASKS

    unknown = sorted(set(tasks) - set(TASKS))
    if unknown:
        raise SystemExit(f"unknown task(s) {unknown}; known: {sorted(TASKS)}")
    acts = actions()
    data = {"actions": acts}
    if tasks:  # the other scenes' recordings (and the actions they were driven by) stay
        data = dict(np.load(PATH))
        if not np.array_equal(data["actions"], acts):
            raise SystemExit(f"{PATH} was recorded with other actions: record every scene again")
    for task in tasks or TASKS:
        for key, value in rollout(task, acts).items():
            data[f"{task}/{key}"] = value
    PATH.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(PATH, **data)
    print(f"wrote {PATH} ({', '.join(tasks) if tasks else f'{len(TASKS)} tasks'} x {STEPS} steps)")


if __name__ == "__main__":
    import sys

    main(sys.argv[1:])
