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


def test_weighted_sum_is_combine_for_every_phase_and_weighting():
    """The task's per-step combiner returns exactly what ``combine`` returns (same order of additions)."""
    rng = np.random.default_rng(0)
    for trial in range(50):
        weights = {name: float(w) for name, w in zip(R.TERM_NAMES, rng.normal(size=len(R.TERM_NAMES))) if rng.uniform() < 0.7}
        values = tuple(float(v) for v in rng.normal(size=len(R.TERM_NAMES)))
        terms = dict(zip(R.TERM_NAMES, values))
        for phase in (R.REACH, R.LIFT):
            assert R.WeightedSum(weights)(values, phase) == R.combine(terms, weights, phase)
    assert R.WeightedSum(R.BASELINE_WEIGHTS)(tuple(1.0 for _ in R.TERM_NAMES), R.REACH)[0] == pytest.approx(1.0)


def test_inside_band_and_smoothness_of_mean_match_their_definitions():
    low, high = np.array([-1.0, 0.0]), np.array([1.0, 3.0])
    for q in (np.array([-0.71, 2.6]), np.array([0.0, 0.44]), np.array([0.69, 1.5])):
        np.testing.assert_array_equal(
            R.inside_band(q, low, high, R.joint_limit_band(low, high, 0.15)), R.joint_limit_proximity(q, low, high, 0.15)
        )
    qacc = np.array([0.3, -1.2, 0.0, 2.0, -0.1, 0.05, 0.7])
    assert R.smoothness_penalty_of_mean(R.mean_abs(qacc)) == R.smoothness_penalty(qacc) == pytest.approx(-math.tanh(np.abs(qacc).mean()))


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
    # the per-step sum is built from the weights once: changing them in place would go unseen, so it is refused
    with pytest.raises(TypeError):
        env.reward_weights["reach_distance"] = 1.0
    env.reward_weights = {"reach_distance": 3.0}
    reward, info = env._evaluate(np.array([0, 0, 0, 0, 0, 0, 0, -1.0]))
    assert reward == pytest.approx(3.0 * info["terms"]["reach_distance"])
    with pytest.raises(ValueError, match="unknown reward term"):
        env.reward_weights = {"reach_distanse": 1.0}


def test_lift_height_term_function():
    assert R.lift_height_reward(True, 0.05, 0.1) == pytest.approx(0.5)
    assert R.lift_height_reward(True, 0.25, 0.1) == 1.0  # capped at the success height
    assert R.lift_height_reward(True, -0.01, 0.1) == 0.0  # pressed into the table: no credit
    assert R.lift_height_reward(False, 0.05, 0.1) == 0.0  # only while grasped
    assert R.lift_height_reward(True, 0.05, 0.2) == pytest.approx(0.25)


def test_lift_height_term_along_a_scripted_lift(make_env):
    """At every state of a real grasp and lift: the fraction of lift_height gained while both pads
    hold the object, capped at 1, and worth its weight in the reward."""
    from rs_panda_grasp.scripted import ScriptedGrasp

    env = make_env("PandaGraspCube", reward={**R.BASELINE_WEIGHTS, "lift_height": 2.0})
    script = ScriptedGrasp()
    script.reset(env)
    seen = {"partial": 0, "full": 0, "held_on_table": 0}
    checked_weight = False
    for _ in range(450):
        action = script()
        _, _, _, info = env.step(action)
        height, term = info["object_height"], info["terms"]["lift_height"]
        if info["grasped"] and info["phase"] == "lift":
            assert term == pytest.approx(min(max(height / 0.1, 0.0), 1.0)), height
            if 0.02 < height < 0.08:
                seen["partial"] += 1
                if not checked_weight:  # at this state, the term adds 2 x its value to the reward
                    with_term, _ = env._evaluate(action)
                    env.reward_weights = dict(R.BASELINE_WEIGHTS)
                    without, _ = env._evaluate(action)
                    env.reward_weights = {**R.BASELINE_WEIGHTS, "lift_height": 2.0}
                    assert with_term - without == pytest.approx(2.0 * height / 0.1)
                    checked_weight = True
            seen["full"] += height > 0.1
            seen["held_on_table"] += abs(height) < 0.002
        else:
            assert term == 0.0
    assert all(seen.values()) and checked_weight, seen


@pytest.mark.parametrize("dist", [0.0, 0.01, 0.024])
def test_lift_phase_distance_and_velocity_terms(cube_env, dist):
    env = cube_env
    _place_object_at_grip_offset(env, [0.0, 0.0, -dist])
    m, d = env._mj_model, env._mj_data
    qvel = np.array([0.1, -0.2, 0.1, 0.2, -0.1, 0.3, 0.2])
    d.qvel[env._arm_dof] = qvel
    mujoco.mj_forward(m, d)
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jacp, jacr, env._grip_site)
    twist = np.concatenate([jacp @ d.qvel, jacr @ d.qvel])  # the grip site's velocity, independently
    assert np.abs(twist).sum() > 0.1
    reward, info = env._evaluate(np.zeros(8))
    t = info["terms"]
    assert info["phase"] == "lift" and info["distance"] == pytest.approx(dist, abs=1e-9)
    assert t["lift_distance"] == pytest.approx(1 - math.tanh(10 * dist))
    assert t["lift_velocity"] == pytest.approx(1 - math.tanh(np.abs(twist).mean()), rel=1e-6)
    assert t["lift_velocity"] < 0.95  # the moving hand is paid less than one at rest
    assert t["reach_distance"] == t["reach_velocity"] == t["reach_gripper_open"] == 0.0  # gated off
    # the object hangs 17 cm up between the open fingers, touching neither: no lift credit
    assert info["object_height"] > 0.1 and not info["left_finger_contact"] and not info["right_finger_contact"]
    assert t["lift_height"] == 0.0 and t["lift_contact"] == 0.0 and t["lift_success"] == 0.0
    expected = t["lift_distance"] + t["lift_velocity"] + 0.5 * t["lift_contact"] + 2.0 * t["lift_success"]
    assert reward == pytest.approx(expected)  # baseline weights 1, 1 (grip 0: no close term)
    d.qvel[env._arm_dof] = 0.0
    mujoco.mj_forward(m, d)
    _, info = env._evaluate(np.zeros(8))
    assert info["terms"]["lift_velocity"] == pytest.approx(1.0)  # at rest


def test_contact_geoms_fingers_counts_any_finger_geom_pads_only_the_pads(make_env):
    """The nearly closed fingers rest their tips on the cube's top: the finger meshes touch it,
    the pads (inner faces, above the tips) do not. Only contact_geoms='fingers' calls that a grasp."""
    results = {}
    for geoms in ("pads", "fingers"):
        env = make_env("PandaGraspCube", contact_geoms=geoms)
        m, d = env._mj_model, env._mj_data
        d.qpos[env._finger_qpos] = [0.005, -0.005]
        mujoco.mj_forward(m, d)
        pad = m.geom("gripper0_right_finger1_pad_collision").id
        d.qpos[env._object_qpos : env._object_qpos + 3] = [d.geom_xpos[pad][0], 0.0, 1.0035 - 0.03]
        d.qpos[env._object_qpos + 3 : env._object_qpos + 7] = [1.0, 0.0, 0.0, 0.0]
        mujoco.mj_forward(m, d)
        touching = {m.geom(int(g)).name for pair in d.contact.geom[: d.ncon] for g in pair if env._is_robot[g]}
        _, info = env._evaluate(np.zeros(8))
        results[geoms] = (env.finger_contacts(), info["grasped"], touching, env._is_left.copy(), env._is_right.copy())
    (pads, pads_grasped, touching, pad_left, pad_right) = results["pads"]
    (fingers, fingers_grasped, touching_too, finger_left, finger_right) = results["fingers"]
    assert touching == touching_too == {"gripper0_right_finger1_collision", "gripper0_right_finger2_collision"}
    assert pads == (False, False) and not pads_grasped
    assert fingers == (True, True) and fingers_grasped
    # the finger sets hold the pads and more
    assert np.all(finger_left >= pad_left) and finger_left.sum() > pad_left.sum() and np.all(finger_right >= pad_right)
    with pytest.raises(ValueError, match="contact_geoms must be 'pads' or 'fingers'"):
        make_env("PandaGraspCube", contact_geoms="palm")
