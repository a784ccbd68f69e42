"""The paper's joint-velocity controller: holding, tracking, the torque law, interpolation."""

import json

import mujoco
import numpy as np
import pytest
from robosuite.controllers import load_composite_controller_config
from robosuite.controllers.composite.composite_controller import REGISTERED_COMPOSITE_CONTROLLERS_DICT

from rs_panda_grasp.controllers import CONFIG_PATH, PAPER_KV, JointVelocityLaw, finger_targets


def test_zero_action_holds_the_pose(cube_env):
    env = cube_env
    start = env.state_vector()[23:26].copy()
    for _ in range(600):
        env.step_vector(np.array([0, 0, 0, 0, 0, 0, 0, -1.0]))
    drift = np.linalg.norm(env.state_vector()[23:26] - start)
    assert drift < 0.002, f"grip site drifted {drift * 1000:.2f} mm"


@pytest.mark.parametrize("joint,ref", [(0, 0.3), (3, -0.4)])
def test_constant_reference_is_tracked(cube_env, joint, ref):
    env = cube_env
    action = np.zeros(8)
    action[joint] = ref  # max_joint_velocity is 1 rad/s by default
    action[7] = -1.0
    velocities = []
    for _ in range(300):  # 1.2 s; joint 4's time constant 1/k_v is 0.25 s
        obs, *_ = env.step_vector(action)
        velocities.append(obs[14:21].copy())
    settled = np.array(velocities[200:])
    target = ref * env._law.max_joint_velocity[joint]
    assert np.all(np.abs(settled[:, joint] - target) < 0.1 * abs(target)), settled[:, joint]
    others = np.delete(settled, joint, axis=1)
    assert np.max(np.abs(others)) < 0.05 * abs(target) + 0.01


def test_torques_match_independent_computation(cube_env):
    env = cube_env
    m, d = env._mj_model, env._mj_data
    rng = np.random.default_rng(3)
    for _ in range(30):
        env.step_vector(rng.uniform(-1, 1, 8))
    law = env._law
    law.set_goal(rng.uniform(-1, 1, 7))
    ref = law.next_reference().copy()
    tau = law.compute(d, ref).copy()
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, M, d.qM)
    dof = env._arm_dof
    qd = d.qvel[dof]
    expected = (
        M[np.ix_(dof, dof)] @ (np.array(PAPER_KV) * (ref - qd))
        + d.qfrc_bias[dof]
        - d.qfrc_passive[dof]
        + m.dof_frictionloss[dof] * np.tanh(ref / law.friction_smoothing)
    )
    low, high = m.actuator_ctrlrange[env._arm_act].T
    np.testing.assert_allclose(tau, np.clip(expected, low, high), rtol=1e-9, atol=1e-9)
    assert np.any(np.abs(expected) > 1.0), "the check must exercise non-trivial torques"


def _numpy_interval(law: JointVelocityLaw):
    """The law's numpy path (``set_goal`` then ``step_physics``) in place of its compiled ``step_interval``."""

    def interval(model, data, arm_action):
        law.set_goal(arm_action)
        law.step_physics(model, data)

    return interval


@pytest.mark.parametrize("task", ["PandaGraspCube", "PandaGraspAnyObjectObstacles"])
def test_compiled_interval_is_the_numpy_path_bit_for_bit(make_env, task):
    """controllers/compiled.py does the numpy path's operations in its order: same torques, same states, to the bit."""
    compiled_env, numpy_env = make_env(task, seed=5), make_env(task, seed=5)
    numpy_env._law.step_interval = _numpy_interval(numpy_env._law)
    rng = np.random.default_rng(7)
    contacts = 0
    for t in range(300):
        a = rng.uniform(-1, 1, 8)
        a[:7] *= 1.5  # past the action range: the clip must agree too
        o1, r1, *_ = compiled_env.step_vector(a)
        o2, r2, *_ = numpy_env.step_vector(a)
        d1, d2 = compiled_env._mj_data, numpy_env._mj_data
        for name in ("qpos", "qvel", "ctrl", "qacc"):
            assert np.array_equal(getattr(d1, name), getattr(d2, name)), f"{task}: {name} differs at step {t}"
        assert np.array_equal(o1, o2) and r1 == r2, f"{task}: state or reward differs at step {t}"
        assert np.array_equal(compiled_env._law.reference, numpy_env._law.reference)
        contacts += d1.ncon
    assert contacts > 0 and np.abs(compiled_env._mj_data.qvel[:7]).max() > 0.1, "the check must move the arm and touch"


def test_compiled_torques_match_mj_mulM_on_random_states(cube_env):
    """The kernel's walk over the sparse qM is MuJoCo's M v, and its clip numpy's: against the numpy path
    (``compute``, with mj_mulM) on 200 random states, half of them with gains high enough to saturate."""
    env = cube_env
    m, d = env._mj_model, env._mj_data
    rng = np.random.default_rng(11)
    clipped = 0
    for trial in range(200):
        kv = PAPER_KV if trial % 2 else [400.0] * 7
        numpy_law, compiled_law = (JointVelocityLaw(m, env._arm_dof, env._arm_act, n_substeps=1, kv=kv) for _ in range(2))
        d.qpos[:7] = rng.uniform(m.jnt_range[:7, 0], m.jnt_range[:7, 1])
        d.qvel[:7] = rng.normal(0.0, 1.0, 7)
        mujoco.mj_forward(m, d)
        action = rng.uniform(-1, 1, 7)
        numpy_law.set_goal(action)
        expected = numpy_law.compute(d, numpy_law.next_reference()).copy()
        compiled_law.step_interval(m, d, action)  # one substep: its torques are computed before the physics step
        np.testing.assert_array_equal(compiled_law.torques, expected)
        clipped += int(np.any((expected == numpy_law.torque_low) | (expected == numpy_law.torque_high)))
    assert clipped > 20, "the high gains must drive some torques into their limits"


def test_applied_ctrl_is_the_law_output(cube_env):
    env = cube_env
    a = np.array([0.5, -0.5, 0.2, 0.3, -0.2, 0.4, 0.6, 1.0])
    env.step_vector(a)
    np.testing.assert_allclose(env._mj_data.ctrl[env._arm_act], env._law.torques)
    np.testing.assert_allclose(env._mj_data.ctrl[env._finger_act], [0.0, 0.0])


def test_reference_is_linearly_interpolated_between_policy_steps():
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><joint name='j' type='hinge'/><geom size='.1'/></body></worldbody>"
        "<actuator><motor joint='j' ctrlrange='-5 5'/></actuator></mujoco>"
    )
    law = JointVelocityLaw(model, [0], [0], n_substeps=4, kv=[1.0], max_joint_velocity=[2.0])
    law.set_goal(np.array([0.5]))  # 1.0 rad/s
    refs = [law.next_reference()[0] for _ in range(4)]
    np.testing.assert_allclose(refs, [0.25, 0.5, 0.75, 1.0])
    assert law.next_reference()[0] == 1.0  # holds at the goal once reached
    law.set_goal(np.array([-0.5]))
    refs = [law.next_reference()[0] for _ in range(4)]
    np.testing.assert_allclose(refs, [0.5, 0.0, -0.5, -1.0])
    law.set_goal(np.array([3.0]))  # clipped to the action range
    assert [law.next_reference()[0] for _ in range(4)][-1] == 2.0


def test_finger_targets_map_open_and_close():
    low, high = np.array([0.0, -0.04]), np.array([0.04, 0.0])
    np.testing.assert_allclose(finger_targets(-1.0, low, high), [0.04, -0.04])
    np.testing.assert_allclose(finger_targets(1.0, low, high), [0.0, 0.0])
    np.testing.assert_allclose(finger_targets(0.0, low, high), [0.02, -0.02])


def test_composite_controller_is_registered_and_loadable():
    assert "PAPER_JOINT_VELOCITY" in REGISTERED_COMPOSITE_CONTROLLERS_DICT
    config = load_composite_controller_config(controller=str(CONFIG_PATH))
    assert config["type"] == "PAPER_JOINT_VELOCITY"
    assert config["body_parts"]["right"]["kv"] == list(PAPER_KV)
    assert json.loads(CONFIG_PATH.read_text())["body_parts"]["arms"]["right"]["gripper"]["type"] == "PAPER_FINGER_POSITION"


@pytest.mark.parametrize("physics_timestep", [0.002, 0.001])
def test_robot_control_path_matches_lean_path(make_env, physics_timestep):
    """robosuite's generic Robot.control path, with our composite controller, gives the same motion, also at
    deploy_check's 1 kHz (the controller once took robosuite's 2 ms macro for the timestep: half the substeps)."""
    lean = make_env("PandaGraspCube", physics_timestep=physics_timestep)
    generic = make_env("PandaGraspCube", lean_step=False, physics_timestep=physics_timestep)
    assert generic.robots[0].part_controllers["right"].law.n_substeps == lean.n_substeps
    assert type(generic.robots[0].composite_controller).__name__ == "PaperJointVelocityComposite"
    rng = np.random.default_rng(0)
    for _ in range(100):
        a = rng.uniform(-1, 1, 8)
        o1, r1, *_ = lean.step_vector(a)
        o2, r2, *_ = generic.step_vector(a)
    np.testing.assert_allclose(o1[:21], o2[:21], atol=1e-4)
    np.testing.assert_allclose(o1[23:26], o2[23:26], atol=1e-4)
