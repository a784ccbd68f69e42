"""The performance-specification penalties (paper Eq. 5-7) at constructed states, and the reward mapping."""

import math

import mujoco
import numpy as np
import pytest
import robosuite

from rs_panda_grasp import rewards as R

JOINT_LIMITS_ONLY = {"joint_limits": 1.0}


def _set_arm(env, q):
    env._mj_data.qpos[env._arm_qpos] = q
    env._mj_data.qvel[env._arm_dof] = 0.0
    mujoco.mj_forward(env._mj_model, env._mj_data)


def test_joint_limit_band_is_15_percent_of_the_range_from_the_nearer_limit(make_env):
    env = make_env("PandaGraspCube", reward=JOINT_LIMITS_ONLY)
    low, high = env._joint_low, env._joint_high
    span = high - low
    q = np.array(
        [
            low[0] + 0.10 * span[0],  # inside, near the lower limit
            high[1] - 0.149 * span[1],  # just inside, near the upper limit
            0.5 * (low[2] + high[2]),  # mid-range
            low[3] + 0.151 * span[3],  # just outside
            high[4] - 0.20 * span[4],  # outside
            env.initial_qpos[5],
            low[6] + 0.001,  # on the limit
        ]
    )
    _set_arm(env, q)
    reward, info = env._evaluate(np.zeros(8))
    np.testing.assert_array_equal(info["joints_near_limit"], [True, True, False, False, False, False, True])
    assert info["terms"]["joint_limits"] == -3.0 and reward == -3.0
    _set_arm(env, env.initial_qpos)  # the authors' q0: joint 4 is 0.454 rad from its limit, band 0.450
    reward, info = env._evaluate(np.zeros(8))
    assert not info["joints_near_limit"].any() and reward == 0.0
    flags = R.joint_limit_proximity(np.array([0.149, 0.851, 0.15]), np.zeros(3), np.ones(3), 0.15)
    np.testing.assert_array_equal(flags, [True, True, False])  # strict: the band edge is outside


def test_smoothness_penalty_uses_mujoco_qacc(make_env):
    env = make_env("PandaGraspCube", reward={"smoothness": 1.0})
    assert R.smoothness_penalty(np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0])) == pytest.approx(-math.tanh(1.0))
    assert R.smoothness_penalty(np.zeros(7)) == 0.0
    # holding still (zero reference velocity): qacc from MuJoCo stays small, step after step
    for _ in range(20):
        _, reward, _, _, info = env.step_vector(np.zeros(8))
        assert info["mean_abs_qacc"] < 0.05 and -0.05 < reward <= 0.0
    # a jerk: full reference velocity on every joint from rest
    _, reward, _, _, info = env.step_vector(np.array([1, -1, 1, -1, 1, -1, 1, 0.0]))
    qacc = env._mj_data.qacc[env._arm_dof]
    assert info["mean_abs_qacc"] == pytest.approx(float(np.mean(np.abs(qacc))))
    assert info["mean_abs_qacc"] > 1.0
    assert info["terms"]["smoothness"] == pytest.approx(-math.tanh(info["mean_abs_qacc"]))
    assert reward == pytest.approx(info["terms"]["smoothness"]) and reward < -0.7


@pytest.fixture
def obstacle_env(make_env):
    return make_env("PandaGraspObstacles", reward={"collision": R.PENALTY_WEIGHTS["collision"]})


def _move_obstacle_to(env, robot_geom, gap, dz=0.0):
    """Put the left cylinder beside ``robot_geom`` (``dz`` below its centre), ``gap`` m from it (negative: overlapping)."""
    m, d = env._mj_model, env._mj_data
    body = env._obstacle_bodies[0]
    cyl = int(np.flatnonzero(env._is_obstacle & (m.geom_bodyid == body))[0])
    g = m.geom(robot_geom).id
    side = 1.0 if d.geom_xpos[g][1] >= d.site_xpos[env._grip_site][1] else -1.0  # from outside the hand
    m.body_pos[body] = d.geom_xpos[g] + np.array([0.0, side * 0.25, dz])
    mujoco.mj_forward(m, d)
    fromto = np.zeros(6)
    for _ in range(3):  # slide along y until the signed distance is the requested gap
        dist = mujoco.mj_geomDistance(m, d, g, cyl, 1.0, fromto)
        m.body_pos[body, 1] -= side * (dist - gap)
        mujoco.mj_forward(m, d)
    assert mujoco.mj_geomDistance(m, d, g, cyl, 1.0, fromto) == pytest.approx(gap, abs=5e-4)
    return m.geom(cyl).name


@pytest.mark.parametrize(
    "robot_geom,dz",
    [
        ("gripper0_right_hand_collision", 0.0),
        ("gripper0_right_finger1_collision", -0.05),  # the cylinder's top below the (wider) hand
        ("robot0_link5_collision", 0.0),
    ],
)
def test_collision_when_the_robot_touches_an_obstacle_and_not_when_clear(obstacle_env, robot_geom, dz):
    env = obstacle_env
    cyl = _move_obstacle_to(env, robot_geom, gap=-0.001, dz=dz)
    reward, info = env._evaluate(np.zeros(8))
    assert info["collision"] and set(info["collision_pair"]) == {cyl, robot_geom} and reward == -5.0
    assert info["terms"]["collision"] == -1.0
    _move_obstacle_to(env, robot_geom, gap=0.003, dz=dz)
    reward, info = env._evaluate(np.zeros(8))
    assert not info["collision"], info["collision_pair"]
    assert info["collision_pair"] is None and reward == 0.0


def test_object_touching_an_obstacle_counts_only_once_lifted(obstacle_env):
    env = obstacle_env
    m, d = env._mj_model, env._mj_data
    body = env._obstacle_bodies[0]
    cube_xy = d.xpos[env._object_body][:2]
    for lift, expected in ((0.0, False), (0.05, True)):
        d.qpos[env._object_qpos + 2] = env.object_rest_z + lift
        # cylinder side 1 mm into the cube's +y face
        m.body_pos[body] = [cube_xy[0], cube_xy[1] + 0.03 + 0.02 - 0.001, env.table_top_z + 0.04 + lift]
        mujoco.mj_forward(m, d)
        reward, info = env._evaluate(np.zeros(8))
        assert info["collision"] is expected, (lift, info["collision_pair"])
        assert reward == (-5.0 if expected else 0.0)


def test_no_obstacles_no_collision_terms(make_env):
    env = make_env("PandaGraspCube", reward=R.PENALTY_WEIGHTS)
    _, info = env._evaluate(np.zeros(8))
    assert info["collision"] is False and info["terms"]["collision"] == 0.0


def test_penalties_add_to_the_baseline_by_their_weights(obstacle_env):
    env = obstacle_env
    q = env.initial_qpos.copy()
    q[0] = env._joint_low[0] + 0.05
    _set_arm(env, q)
    _move_obstacle_to(env, "gripper0_right_hand_collision", gap=-0.001)
    action = np.array([0, 0, 0, 0, 0, 0, 0, -1.0])
    env.reward_weights = R.validate_weights(R.BASELINE_WEIGHTS)
    base, info = env._evaluate(action)
    env.reward_weights = R.validate_weights({**R.BASELINE_WEIGHTS, **R.PENALTY_WEIGHTS})
    full, info_full = env._evaluate(action)
    t = info_full["terms"]
    assert set(t) == set(R.TERM_NAMES)
    assert t["joint_limits"] == -1.0 and t["collision"] == -1.0 and t["smoothness"] < 0
    assert full - base == pytest.approx(1.0 * t["joint_limits"] + 1.0 * t["smoothness"] + 5.0 * t["collision"])


def test_reward_mapping_validation():
    with pytest.raises(ValueError, match=r"unknown reward term 'colision'; valid terms: reach_distance, .*collision"):
        R.validate_weights({"colision": 5.0})
    with pytest.raises(ValueError, match="weight for 'smoothness' must be a finite number"):
        R.validate_weights({"smoothness": float("inf")})
    with pytest.raises(ValueError, match="weight for 'collision'"):
        R.validate_weights({"collision": True})
    with pytest.raises(ValueError, match=r"got '1e-3' \(YAML reads 1e-3 as a string; write it with a dot, e.g. 1.0e-3\)"):
        R.validate_weights({"smoothness": "1e-3"})
    with pytest.raises(ValueError, match="weight for 'joint_limits'"):
        R.validate_weights({"joint_limits": "1"})
    with pytest.raises(TypeError, match="mapping"):
        R.validate_weights([("collision", 5.0)])
    assert R.validate_weights({"collision": 5}) == {"collision": 5.0}
    with pytest.raises(ValueError, match="unknown reward term 'smoothing'"):
        robosuite.make("PandaGraspObstacles", robots="Panda", reward={"smoothing": 1.0})
    assert set(R.PENALTY_WEIGHTS) <= set(R.TERM_PHASE) and R.PENALTY_WEIGHTS == {
        "joint_limits": 1.0,
        "smoothness": 1.0,
        "collision": 5.0,
    }
