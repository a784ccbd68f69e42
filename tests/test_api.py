"""Registries, the gymnasium API, determinism, bad input and instability handling."""

import gymnasium as gym
import numpy as np
import pytest
import robosuite
from gymnasium.utils.env_checker import check_env
from robosuite.environments.base import REGISTERED_ENVS

import rs_panda_grasp  # noqa: F401


def test_registered_in_robosuite_and_gymnasium():
    assert "PandaGraspCube" in REGISTERED_ENVS
    assert "PandaGraspEnv" not in REGISTERED_ENVS  # the abstract base is not a task
    env = robosuite.make("PandaGraspCube", robots="Panda")
    assert env.control_freq == 250 and env.horizon == 600 and env.model_timestep == 0.002
    assert env.hard_reset is False
    env.close()
    genv = gym.make("rs_panda_grasp/PandaGraspCube-v0")
    assert genv.observation_space.shape == (46,)
    assert genv.action_space.shape == (8,)
    assert np.all(genv.action_space.low == -1) and np.all(genv.action_space.high == 1)
    genv.close()


def test_gymnasium_env_checker_passes():
    env = gym.make("rs_panda_grasp/PandaGraspCube-v0").unwrapped
    check_env(env, skip_render_check=True)
    env.close()


def test_truncated_at_horizon():
    env = gym.make("rs_panda_grasp/PandaGraspCube-v0", horizon=20)
    env.reset(seed=0)
    for t in range(20):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        assert not terminated
        assert truncated == (t == 19)
    env.close()


def _rollout(seed, steps=100):
    env = gym.make("rs_panda_grasp/PandaGraspCube-v0")
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    out = [obs]
    for _ in range(steps):
        obs, r, term, trunc, _ = env.step(env.action_space.sample())
        out.append(np.concatenate([obs, [r, term, trunc]]))
    env.close()
    return out


def test_same_seed_same_transitions():
    a, b = _rollout(7), _rollout(7)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    c = _rollout(8)
    assert any(not np.array_equal(x, y) for x, y in zip(a[1:], c[1:]))


def test_bad_inputs_raise_clear_errors(cube_env):
    with pytest.raises(ValueError, match=r"shape \(8,\).*got shape \(7,\)"):
        cube_env.step(np.zeros(7))
    with pytest.raises(ValueError, match="non-finite entries at indices \\[2\\]"):
        cube_env.step_vector(np.array([0, 0, np.nan, 0, 0, 0, 0, 0]))
    with pytest.raises(TypeError, match="unknown option.*'cube_colour'"):
        robosuite.make("PandaGraspCube", robots="Panda", cube_colour="red")
    with pytest.raises(TypeError, match="unknown option.*'initialization_noise'"):  # the task's joint_noise replaces it
        robosuite.make("PandaGraspCube", robots="Panda", initialization_noise=None)
    with pytest.raises(ValueError, match="robots='Panda'"):
        robosuite.make("PandaGraspCube", robots="Sawyer")
    with pytest.raises(ValueError, match="unknown reward term 'lift_sucess'"):
        robosuite.make("PandaGraspCube", robots="Panda", reward={"lift_sucess": 1.0})
    with pytest.raises(ValueError, match="unknown task 'NoSuchTask'"):
        rs_panda_grasp.GraspGymEnv("NoSuchTask")


def test_unstable_simulation_truncates_with_a_flag(cube_env):
    env = cube_env
    env._mj_data.qvel[env._arm_dof] = 1e12  # blow the state up
    obs, reward, terminated, truncated, info = env.step_vector(np.zeros(8))
    assert info["sim_unstable"]
    assert truncated and not terminated
    assert np.all(np.isfinite(obs)) and np.isfinite(reward)
    with pytest.raises(ValueError, match="terminated episode"):
        env.step_vector(np.zeros(8))


def _scripted_until_success(env, script, limit=600):
    """Step the gym env with the scripted grasp until its first successful step; (step, last result)."""
    for t in range(limit):
        result = env.step(script())
        if result[4]["success"]:
            return t, result
    raise AssertionError("the scripted grasp never succeeded")


def test_terminate_on_success_ends_the_episode_at_the_first_successful_step():
    from rs_panda_grasp.scripted import ScriptedGrasp
    from rs_panda_grasp.train import make_env

    # default (the paper's fixed-length episodes): success does not terminate
    env = rs_panda_grasp.GraspGymEnv("PandaGraspCube", horizon=600)
    env.reset(seed=0)
    script = ScriptedGrasp()
    script.reset(env.env)
    first, (_, _, terminated, truncated, _) = _scripted_until_success(env, script)
    assert 50 < first < 599 and not terminated and not truncated
    env.step(script())  # the episode goes on
    env.close()
    # terminate_on_success: the same run, through the training wrapper, ends at that very step
    env = make_env("PandaGraspCube", {"horizon": 600, "terminate_on_success": True})
    env.reset(seed=0)
    script = ScriptedGrasp()
    script.reset(env.unwrapped.env)
    for t in range(first):
        _, _, terminated, truncated, info = env.step(script())
        assert not terminated and not truncated and not info  # EpisodeStats: empty until the end
    _, reward, terminated, truncated, info = env.step(script())
    assert terminated and not truncated
    stats = info["episode_stats"]
    assert stats["success"] and stats["success_steps"] == 1 and stats["length"] == first + 1
    assert reward > 2.0  # the success weight (2) counts on the terminating step
    with pytest.raises(ValueError, match="terminated episode"):
        env.step(script())
    env.close()
    # robosuite's own step says done on the same step
    task = robosuite.make("PandaGraspCube", robots="Panda", terminate_on_success=True)
    task.reset()
    script = ScriptedGrasp()
    script.reset(task)
    for t in range(first + 1):
        *_, done, info = task.step(script())
        assert done == (t == first) == info["success"], t
    task.close()


def test_a_gym_reset_seed_gives_the_start_of_the_evaluation_episode_with_that_seed():
    from rs_panda_grasp.gym_env import make_task
    from rs_panda_grasp.rollout import reset_episode

    options = {"object_xy_range": [0.05, 0.05], "joint_noise": 0.02}
    env = gym.make("rs_panda_grasp/PandaGraspCube-v0", **options)
    task = make_task("PandaGraspCube", options)  # what evaluate runs
    starts = []
    for seed in (7, 8):
        obs, _ = env.reset(seed=seed)
        reset_episode(task, seed)
        np.testing.assert_array_equal(obs, task.state_vector())
        starts.append(obs)
    assert np.abs(starts[0] - starts[1]).max() > 1e-3  # the seeds draw different starts
    env.close()
    task.close()


def test_robosuite_users_find_what_replaces_the_options_the_task_fixes_and_a_closed_env_resets():
    """A robosuite user's first tries: initialization_noise or controller_configs are refused saying what to set
    instead; camera options on the state-only gymnasium id are refused, not silently dropped; close() then
    reset() rebuilds the simulation (it was an AttributeError on None), to the same seeded start."""
    import gymnasium
    import robosuite

    with pytest.raises(TypeError, match=r"'initialization_noise': fixed by the task; joint_noise"):
        robosuite.make("PandaGraspCube", robots="Panda", initialization_noise={"magnitude": 0.1, "type": "gaussian"})
    with pytest.raises(TypeError, match=r"'controller_configs': the paper's joint-velocity law is built in; set kv"):
        robosuite.make("PandaGraspCube", robots="Panda", controller_configs={})
    with pytest.raises(ValueError, match=r"seed must be a whole number >= 0 \(or None\), got 'abc'"):  # was numpy's SeedSequence error
        robosuite.make("PandaGraspCube", robots="Panda", seed="abc")
    with pytest.raises(ValueError, match=r"use_camera_obs: this front end returns the 46-dim state only"):
        gymnasium.make("rs_panda_grasp/PandaGraspCube-v0", use_camera_obs=True, has_offscreen_renderer=True)
    env = gymnasium.make("rs_panda_grasp/PandaGraspCube-v0", joint_noise=0.02)
    first, _ = env.reset(seed=5)
    env.close()
    again, _ = env.reset(seed=5)
    assert np.array_equal(first, again) and env.step(env.action_space.sample())[0].shape == first.shape
    env.close()


@pytest.mark.parametrize(("flag", "value"), [("terminate_on_success", "false"), ("lean_step", 1), ("hard_reset", "no")])
def test_a_task_flag_must_be_a_boolean(flag, value):
    """bool("false") is True: a string or a number passed as a flag was taken as true."""
    with pytest.raises(ValueError, match=f"{flag} must be true or false, got {value!r}"):
        robosuite.make("PandaGraspCube", robots="Panda", **{flag: value})
