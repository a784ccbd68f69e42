"""Reward terms at constructed states, the 2.5 cm phase switch and success detection."""

import math

import mujoco
import numpy as np
import pytest

from rs_panda_grasp import rewards as R


def test_term_functions():
    assert R.distance_reward(0.0, 10) == 1.0
    assert R.distance_reward(0.1, 10) == pytest.approx(1 - math.tanh(1.0))
    assert R.distance_reward(0.1, 1) == pytest.approx(1 - math.tanh(0.1))
    v = np.array([0.1, -0.1, 0.2, 0.0, 0.0, 0.2])
    assert R.velocity_reward(v, 0.05, 0.08) == pytest.approx(1 - math.tanh(0.1))
    assert R.velocity_reward(v, 0.09, 0.08) == 0.0
    assert R.gripper_open_reward(-0.7) == pytest.approx(0.7) and R.gripper_open_reward(0.7) == 0.0
    assert R.gripper_close_reward(0.7) == pytest.approx(0.7) and R.gripper_close_reward(-0.7) == 0.0
    assert R.contact_reward(True, True) == 1.0
    assert R.contact_reward(True, False) == 0.0 and R.contact_reward(False, True) == 0.0
    assert R.success_reward(True) == 1.0 and R.success_reward(False) == 0.0


def test_combine_gates_by_phase():
    terms = {"reach_distance": 0.5, "lift_distance": 0.5, "lift_contact": 1.0}
    total, gated = R.combine(terms, R.BASELINE_WEIGHTS, R.REACH)
    assert total == pytest.approx(0.6 * 0.5) and gated["lift_contact"] == 0.0
    total, gated = R.combine(terms, R.BASELINE_WEIGHTS, R.LIFT)
    assert total == pytest.approx(0.5 + 0.5) and gated["reach_distance"] == 0.0


def _place_object_at_grip_offset(env, offset):
    """Move the (free) object so that grip site - object = -offset... i.e. object = grip + offset."""
    d = env._mj_data
    grip = d.site_xpos[env._grip_site].copy()
    d.qpos[env._object_qpos : env._object_qpos + 3] = grip + np.asarray(offset)
    d.qvel[env._object_qvel : env._object_qvel + 6] = 0
    mujoco.mj_forward(env._mj_model, d)


def test_reward_far_from_the_object(cube_env):
    env = cube_env
    reward, info = env._evaluate(np.array([0, 0, 0, 0, 0, 0, 0, -1.0]))
    d = info["distance"]
    assert d > 0.15 and info["phase"] == "reach"
    t = info["terms"]
    assert t["reach_distance"] == pytest.approx(1 - math.tanh(10 * d))
    assert t["reach_velocity"] == 0.0  # beyond 8 cm
    assert t["reach_gripper_open"] == 1.0
    assert reward == pytest.approx(0.6 * t["reach_distance"] + 0.1 * 1.0)
    assert t["lift_distance"] == 0.0 and t["lift_success"] == 0.0


@pytest.mark.parametrize("dist,phase", [(0.024, "lift"), (0.026, "reach"), (0.0, "lift"), (0.06, "reach")])
def test_phase_switch_at_2_5_cm(cube_env, dist, phase):
    env = cube_env
    _place_object_at_grip_offset(env, [0.0, 0.0, -dist])
    _, info = env._evaluate(np.zeros(8))
    assert info["distance"] == pytest.approx(dist, abs=1e-9)
    assert info["phase"] == phase
    if phase == "reach":
        assert info["terms"]["reach_velocity"] == pytest.approx(1.0)  # robot at rest, within 8 cm
        assert info["terms"]["lift_distance"] == 0.0


def test_gripper_terms_reverse_in_the_lift_phase(cube_env):
    env = cube_env
    _place_object_at_grip_offset(env, [0.0, 0.0, -0.01])
    r_close, info_close = env._evaluate(np.array([0, 0, 0, 0, 0, 0, 0, 0.8]))
    r_open, info_open = env._evaluate(np.array([0, 0, 0, 0, 0, 0, 0, -0.8]))
    assert info_close["terms"]["lift_gripper_close"] == pytest.approx(0.8)
    assert info_open["terms"]["lift_gripper_close"] == 0.0
    assert info_open["terms"]["reach_gripper_open"] == 0.0  # reach term is gated off
    assert r_close - r_open == pytest.approx(0.1 * 0.8)


def test_success_needs_grasp_and_lift(cube_env):
    env = cube_env
    # lifted but not grasped: object floating 12 cm up, fingers not touching it
    d = env._mj_data
    d.qpos[env._object_qpos + 2] = env.object_rest_z + 0.12
    mujoco.mj_forward(env._mj_model, d)
    _, info = env._evaluate(np.zeros(8))
    assert info["object_height"] > 0.1 and not info["grasped"] and not info["success"]
    assert not env._check_success()


def test_reward_weights_are_configurable(make_env):
    env = make_env("PandaGraspCube", reward={"reach_distance": 2.0})
    reward, info = env._evaluate(np.array([0, 0, 0, 0, 0, 0, 0, -1.0]))
    assert reward == pytest.approx(2.0 * info["terms"]["reach_distance"])
