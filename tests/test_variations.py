"""Position offsets, random placement and joint noise (paper Tables 2-3): options, validation, seeding."""

import gymnasium as gym
import numpy as np
import pytest
import robosuite


def _object_xy(env):
    return env._mj_data.xpos[env._object_body][:2].copy()


@pytest.mark.parametrize("offset", [(0.1, 0.0), (0.0, 0.2), [-0.08, 0.0]])  # lists: as YAML gives them
def test_object_offset_moves_the_start(make_env, offset):
    env = make_env("PandaGraspCube", object_offset=offset)
    np.testing.assert_allclose(_object_xy(env), np.array([0.0, -0.1]) + offset, atol=1e-9)


def test_object_xy_range_draws_inside_the_box(make_env):
    env = make_env("PandaGraspSmallCube", object_offset=(0.05, 0.0), object_xy_range=(0.08, 0.02))
    starts = []
    for _ in range(12):
        env.reset()
        starts.append(_object_xy(env))
    starts = np.array(starts)
    d = starts - [0.05, -0.1]
    assert np.all(np.abs(d[:, 0]) <= 0.08) and np.all(np.abs(d[:, 1]) <= 0.02)
    assert d[:, 0].std() > 0.02 and d[:, 1].std() > 0.004  # spread over the box, not a fixed spot
    assert env.object_rest_z == pytest.approx(env.table_top_z + 0.02)


def test_joint_noise_is_a_fraction_of_each_joints_range(make_env):
    env = make_env("PandaGraspCube", joint_noise=0.02)
    span = env._joint_high - env._joint_low
    deltas = []
    for _ in range(10):
        env.reset()
        deltas.append(env._mj_data.qpos[env._arm_qpos] - env.initial_qpos)
    deltas = np.array(deltas)
    assert np.all(np.abs(deltas) <= 0.02 * span + 1e-12)
    assert np.all(np.abs(deltas).max(axis=0) > 0.005 * span)  # every joint is perturbed
    big = make_env("PandaGraspCube", joint_noise=0.4)  # joint 4 is 0.45 rad from its limit: clipping
    for _ in range(10):
        big.reset()
        q = big._mj_data.qpos[big._arm_qpos]
        assert np.all(q >= big._joint_low + 1e-3 - 1e-12) and np.all(q <= big._joint_high - 1e-3 + 1e-12)


@pytest.mark.parametrize(
    "options,match",
    [
        (dict(object_offset=(0.1,)), "object_offset must be two finite numbers"),
        (dict(object_offset="far"), "object_offset must be two"),
        (dict(object_offset=(0.1, float("nan"))), "object_offset"),
        (dict(object_xy_range=(-0.01, 0.0)), "object_xy_range must be non-negative"),
        (dict(object_offset=(0.3, 0.0), object_xy_range=(0.1, 0.0)), "off the table"),
        (dict(joint_noise=0.7), "joint_noise must be a fraction"),
        (dict(joint_noise=True), "joint_noise"),
        (dict(object_xy=(0.0, 0.0, 0.0)), "object_xy must be two"),
        (dict(horizon=0), "horizon must be a whole number of policy steps >= 1, got 0"),
        (dict(horizon=-10), "horizon must be"),
        (dict(horizon="100"), "horizon must be .* got '100'"),
        (dict(horizon=True), "horizon must be"),
        (dict(horizon=2.5), "horizon must be"),
        (dict(control_freq=0), "control_freq must be a positive number .* got 0"),
        (dict(control_freq=float("inf")), "control_freq must be"),
        (dict(kv="x"), "kv must be a number or 7 numbers, got 'x'"),
        (dict(max_joint_velocity=[1.0, 2.0]), "max_joint_velocity must be a scalar or have 7 entries"),
        (dict(friction_smoothing="x"), "friction_smoothing must be a positive number"),
    ],
)
def test_variation_options_are_validated(options, match):
    with pytest.raises(ValueError, match=match):
        robosuite.make("PandaGraspCube", robots="Panda", **options)


def _episode(seed, steps=60):
    env = gym.make(
        "rs_panda_grasp/PandaGraspObstacles-v0", object_xy_range=(0.05, 0.03), joint_noise=0.02, object_offset=(0.02, 0.0)
    )
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    out = [obs]
    for _ in range(steps):
        obs, reward, *_ = env.step(env.action_space.sample())
        out.append(np.append(obs, reward))
    env.close()
    return np.concatenate(out)


def test_a_seed_reproduces_an_episode_with_randomisation_on():
    a, b, c = _episode(3), _episode(3), _episode(4)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a[:46], c[:46])  # another seed: another start (joints and object)
