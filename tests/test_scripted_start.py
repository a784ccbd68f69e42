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
    assert env.scripted_start_taken == 300 and task.timestep == 0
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
        taken.append(env.scripted_start_taken)
    assert 0 < sum(k > 0 for k in taken) < 12
    assert all(k == 0 or 10 <= k <= 50 for k in taken)
    again = []
    for seed in range(12):
        env.reset(seed=seed)
        again.append(env.scripted_start_taken)
    assert taken == again
    never = _env(horizon=5)
    never.reset(seed=0)
    assert never.scripted_start_taken == 0


@pytest.mark.parametrize("options,match", [
    ({"scripted_start": 1.5}, "scripted_start must be a probability"),
    ({"scripted_start_steps": [50, 10]}, "scripted_start_steps must be"),
])
def test_bad_values_are_rejected(options, match):
    # a front-end option (the task itself knows no warm start)
    with pytest.raises(ValueError, match=match):
        _env(**options)


def test_evaluation_switches_warm_starts_off():
    from rs_panda_grasp.evaluate import evaluate

    result = evaluate("zero", "PandaGraspCube", {"horizon": 10, "scripted_start": 1.0}, episodes=1, workers=1)
    # evaluate() itself forces 0 unless told otherwise on the command line; here told 1.0 explicitly
    assert result["env_options"]["scripted_start"] == 1.0
    result = evaluate("zero", "PandaGraspCube", {"horizon": 10}, episodes=1, workers=1)
    assert result["env_options"]["scripted_start"] == 0.0 and result["successes"] == 0


def test_schedule_anneals_linearly_and_reaches_every_env():
    from stable_baselines3.common.vec_env import DummyVecEnv

    from rs_panda_grasp.train import make_env, scripted_start_probability

    assert scripted_start_probability(0.8, None, 500, 1000) == 0.8
    assert scripted_start_probability(0.8, 0.0, 0, 1000) == pytest.approx(0.8)
    assert scripted_start_probability(0.8, 0.0, 500, 1000) == pytest.approx(0.4)
    assert scripted_start_probability(0.8, 0.0, 2000, 1000) == pytest.approx(0.0)
    venv = DummyVecEnv([lambda: make_env("PandaGraspCube", {"scripted_start": 0.8, "horizon": 5})] * 2)
    venv.env_method("set_scripted_start", 0.25)
    assert [e.unwrapped.scripted_start for e in venv.envs] == [0.25, 0.25]
    with pytest.raises(ValueError, match="scripted_start"):
        venv.env_method("set_scripted_start", 1.5, indices=[0])
    venv.close()


@pytest.mark.parametrize("probability, from_q0", [(1.0, False), (0.0, True)])
def test_episode_stats_say_whether_the_episode_began_at_q0(probability, from_q0):
    from rs_panda_grasp.train import make_env

    env = make_env("PandaGraspCube", {"scripted_start": probability, "scripted_start_steps": [5, 5], "horizon": 3})
    env.reset(seed=1)
    info = {}
    for _ in range(3):
        *_, info = env.step(np.zeros(8))
    assert info["episode_stats"]["from_q0"] is from_q0
    env.close()


def test_the_task_knows_no_warm_start():
    """The warm start is the gymnasium front end's: the robosuite task refuses its options."""
    with pytest.raises(TypeError, match="unknown option.*'scripted_start'"):
        robosuite.make("PandaGraspCube", robots="Panda", scripted_start=0.5)
