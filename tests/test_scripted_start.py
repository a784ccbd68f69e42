"""The scripted warm start (a training-only reverse curriculum) and that evaluation ignores it."""

import gymnasium as gym
import numpy as np
import pytest
import robosuite


def _env(**options):
    return gym.make("rs_panda_grasp/PandaGraspCube-v0", **options).unwrapped


def test_warm_start_lands_in_the_scripted_grasp_and_episode_runs_full_horizon():
    env = _env(scripted_start=1.0, scripted_start_steps=[300, 300], horizon=30)
    env.reset(seed=0)
    task = env.env
    assert task.scripted_start_taken == 300 and task.timestep == 0
    left, right = task.finger_contacts()
    assert left and right, "after 300 scripted steps the pads hold the cube"
    steps = 0
    truncated = False
    while not truncated:
        _, _, _, truncated, info = env.step(np.array([0, 0, 0, 0, 0, 0, 0, 1.0]))
        steps += 1
    assert steps == 30 and info["grasped"]


def test_probability_and_seeding():
    env = _env(scripted_start=0.5, scripted_start_steps=[10, 50], horizon=5)
    taken = []
    for seed in range(12):
        env.reset(seed=seed)
        taken.append(env.env.scripted_start_taken)
    assert 0 < sum(k > 0 for k in taken) < 12
    assert all(k == 0 or 10 <= k <= 50 for k in taken)
    again = []
    for seed in range(12):
        env.reset(seed=seed)
        again.append(env.env.scripted_start_taken)
    assert taken == again
    never = _env(horizon=5)
    never.reset(seed=0)
    assert never.env.scripted_start_taken == 0


@pytest.mark.parametrize("options,match", [
    ({"scripted_start": 1.5}, "scripted_start must be a probability"),
    ({"scripted_start_steps": [50, 10]}, "scripted_start_steps must be"),
])
def test_bad_values_are_rejected(options, match):
    with pytest.raises(ValueError, match=match):
        robosuite.make("PandaGraspCube", robots="Panda", **options)


def test_evaluation_switches_warm_starts_off():
    from rs_panda_grasp.evaluate import evaluate

    result = evaluate("zero", "PandaGraspCube", {"horizon": 10, "scripted_start": 1.0}, episodes=1, workers=1)
    # evaluate() itself forces 0 unless told otherwise on the command line; here told 1.0 explicitly
    assert result["env_options"]["scripted_start"] == 1.0
    result = evaluate("zero", "PandaGraspCube", {"horizon": 10}, episodes=1, workers=1)
    assert result["env_options"]["scripted_start"] == 0.0 and result["successes"] == 0
