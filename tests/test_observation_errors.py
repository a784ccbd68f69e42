"""Training on a real cell's sensing errors (the gym front end's ``observation_errors``): the policy reads
them, nothing else does."""

from __future__ import annotations

import numpy as np
import pytest

from rs_panda_grasp.gym_env import GraspGymEnv, make_task, split_options, without_warm_start
from rs_panda_grasp.perturbations import STREAM, Perturbations, PerturbedPolicy
from rs_panda_grasp.policies import ZeroPolicy
from rs_panda_grasp.scripted import nominal_hand_rotation
from rs_panda_grasp.tasks.state import STATE_LAYOUT
from rs_panda_grasp.training.config import check_env_options
from rs_panda_grasp.training.dagger_episodes import collect_episode

OBJECT_POS, GRIP_TO_OBJECT = STATE_LAYOUT["object_pos"], STATE_LAYOUT["gripper_to_object_pos"]
BIAS = {"observation_errors": {"object_position_bias": 0.01}}


def _other_entries(obs: np.ndarray) -> np.ndarray:
    keep = np.ones(obs.shape[-1], dtype=bool)
    keep[OBJECT_POS] = keep[GRIP_TO_OBJECT] = False
    return obs[..., keep]


def test_calibration_offset_moves_only_the_observed_object_blocks_and_never_the_physics():
    true_env, seen_env = GraspGymEnv("PandaGraspCube"), GraspGymEnv("PandaGraspCube", **BIAS)
    actions = np.random.default_rng(3).uniform(-1, 1, size=(40, 8))
    biases = []
    for seed in (11, 12, 11):
        true_obs, _ = true_env.reset(seed=seed)
        seen_obs, _ = seen_env.reset(seed=seed)
        episode_bias = seen_obs[OBJECT_POS] - true_obs[OBJECT_POS]
        for action in actions:
            np.testing.assert_array_equal(seen_env.env.state_vector(), true_env.env.state_vector())  # same physics
            shift = seen_obs[OBJECT_POS] - true_obs[OBJECT_POS]
            np.testing.assert_allclose(shift, episode_bias, atol=1e-12)  # one offset per episode
            np.testing.assert_allclose(seen_obs[GRIP_TO_OBJECT] - true_obs[GRIP_TO_OBJECT], -shift, atol=1e-12)
            np.testing.assert_array_equal(_other_entries(seen_obs), _other_entries(true_obs))
            true_obs, true_r, *_ = true_env.step(action)
            seen_obs, seen_r, *_ = seen_env.step(action)
            assert seen_r == true_r  # the reward reads the true state
        assert episode_bias[2] == 0.0 and 0.0 < np.abs(episode_bias[:2]).max() <= 0.01
        biases.append(episode_bias)
    assert not np.allclose(biases[0], biases[1])  # each episode its own offset
    np.testing.assert_array_equal(biases[0], biases[2])  # and the same one for the same seed


def test_training_draws_the_offset_evaluation_perturb_draws_for_that_seed():
    seed = 424242
    seen_env = GraspGymEnv("PandaGraspCube", **BIAS)
    seen_obs, _ = seen_env.reset(seed=seed)
    wrapped = PerturbedPolicy(ZeroPolicy(), Perturbations(object_position_bias=0.01), np.random.default_rng([STREAM, seed]))
    wrapped.reset(seen_env.env)
    np.testing.assert_array_equal(wrapped.observe(seen_env.env.state_vector().copy()), seen_obs)


def test_dagger_labels_the_true_state_and_records_what_the_policy_reads():
    true_env, seen_env = GraspGymEnv("PandaGraspCube"), GraspGymEnv("PandaGraspCube", **without_warm_start({**BIAS, "scripted_start": 0.5}))
    nominal = nominal_hand_rotation(true_env.env)
    true_ep = collect_episode(true_env, {}, nominal, None, 5, 0.99)
    seen_ep = collect_episode(seen_env, {}, nominal, None, 5, 0.99)
    np.testing.assert_array_equal(seen_ep.labels, true_ep.labels)  # the teacher acts on the simulator
    np.testing.assert_array_equal(seen_ep.rewards, true_ep.rewards)
    assert seen_ep.success and true_ep.success
    shift = seen_ep.obs[:, OBJECT_POS] - true_ep.obs[:, OBJECT_POS]
    assert np.abs(shift[:, :2]).max() > 1e-4 and np.ptp(shift, axis=0).max() < 1e-6  # float32 records
    np.testing.assert_array_equal(_other_entries(seen_ep.obs), _other_entries(true_ep.obs))


@pytest.mark.parametrize("errors, words", [
    ({"action_delay": 1}, "takes only the sensing errors"),
    ({"grasp_friction_scale": 0.5}, "grasp_friction_range"),
    ({"object_position_bias": -0.01}, "object_position_bias must be >= 0"),
    ({"camera_tilt": 0.1}, "takes only the sensing errors"),
])
def test_bad_observation_errors_are_refused_by_the_config_check(errors, words):
    problem = check_env_options("PandaGraspCube", {"observation_errors": errors})
    assert problem is not None and words in problem, problem


def test_evaluation_tasks_are_observed_without_training_errors():
    options = {**BIAS, "joint_noise": 0.02}
    assert split_options(options)[0] == {"joint_noise": 0.02}
    task = make_task("PandaGraspCube", options)  # the task never sees the front end's option
    task.close()
