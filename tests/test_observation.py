"""The 46-dim state: each slice equals the MuJoCo quantity it names."""

import math

import mujoco
import numpy as np
import pytest
from robosuite.wrappers import GymWrapper

from rs_panda_grasp import rewards as R
from rs_panda_grasp.tasks import GYM_WRAPPER_KEYS, STATE_DIM, STATE_LAYOUT
from rs_panda_grasp.tasks.compiled import reward_inputs


def _wxyz_to_xyzw(q):
    return np.array([q[1], q[2], q[3], q[0]])


def test_state_slices_equal_mujoco_quantities(cube_env):
    env = cube_env
    rng = np.random.default_rng(1)
    for _ in range(40):
        obs, *_ = env.step_vector(rng.uniform(-1, 1, 8))
    m, d = env._mj_model, env._mj_data
    assert obs.shape == (STATE_DIM,) == (46,)
    q = d.qpos[env._arm_qpos]
    part = {k: obs[s] for k, s in STATE_LAYOUT.items()}
    np.testing.assert_allclose(part["joint_pos_sin"], np.sin(q))
    np.testing.assert_allclose(part["joint_pos_cos"], np.cos(q))
    np.testing.assert_allclose(part["joint_vel"], d.qvel[env._arm_dof])
    finger_id = [m.joint(f"gripper0_right_finger_joint{i}").qposadr[0] for i in (1, 2)]
    np.testing.assert_allclose(part["gripper_qpos"], d.qpos[finger_id])
    site = m.site("gripper0_right_grip_site").id
    np.testing.assert_allclose(part["eef_pos"], d.site_xpos[site])
    # orientation: the quaternion rotates like the site frame
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.array([part["eef_quat"][3], *part["eef_quat"][:3]]))
    np.testing.assert_allclose(R.reshape(3, 3), d.site_xmat[site].reshape(3, 3), atol=1e-9)
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jacp, jacr, site)
    np.testing.assert_allclose(part["eef_linvel"], jacp @ d.qvel, atol=1e-9)
    np.testing.assert_allclose(part["eef_angvel"], jacr @ d.qvel, atol=1e-9)
    body = m.body("object_main").id
    np.testing.assert_allclose(part["object_pos"], d.xpos[body])
    np.testing.assert_allclose(part["object_quat"], _wxyz_to_xyzw(d.xquat[body]))
    np.testing.assert_allclose(part["gripper_to_object_pos"], d.site_xpos[site] - d.xpos[body])


def test_state_is_current_after_a_step(cube_env):
    """Kinematics are recomputed after integration: site position matches a fresh mj_forward."""
    env = cube_env
    env.step_vector(np.array([1.0, 1.0, 0, 0, 0, 0, 0, -1.0]))
    obs = env.state_vector().copy()
    mujoco.mj_forward(env._mj_model, env._mj_data)
    np.testing.assert_allclose(obs, env.state_vector(), atol=1e-12)


def test_robosuite_observables_and_gym_wrapper_give_the_same_vector(cube_env):
    env = cube_env
    obs = env.reset()
    assert obs["robot0_proprio-state"].shape == (36,)
    assert obs["object-state"].shape == (10,)
    np.testing.assert_allclose(np.concatenate([obs["robot0_proprio-state"], obs["object-state"]]), env.state_vector())
    wrapped = GymWrapper(env, keys=GYM_WRAPPER_KEYS)
    flat, _ = wrapped.reset(seed=0)
    assert flat.shape == (46,)
    a = np.array([0.2, -0.1, 0.1, 0.3, 0, 0, 0, 0.5])
    flat, *_ = wrapped.step(a)
    np.testing.assert_allclose(flat, env.state_vector(), atol=1e-12)
    # default keys: the same numbers, object block first
    default = GymWrapper(env)
    flat, *_ = default.step(a)
    np.testing.assert_allclose(flat, np.concatenate([env.state_vector()[36:], env.state_vector()[:36]]), atol=1e-12)


def _dict_state(obs):
    return np.concatenate([obs["robot0_proprio-state"], obs["object-state"]])


def test_observation_dicts_are_the_current_state_at_every_step():
    """The observables read one state computed per update: it must be this step's, on both step paths.

    Compared at each step with the gym path's vector for the same actions from the same seeded start,
    and with a state recomputed after a fresh ``mj_forward``.
    """
    import robosuite

    from rs_panda_grasp.tasks import PandaGraspCube

    actions = np.random.default_rng(3).uniform(-1, 1, (25, 8))
    lean = PandaGraspCube(robots="Panda", seed=5)
    gym_twin = PandaGraspCube(robots="Panda", seed=5)
    generic = robosuite.make("PandaGraspCube", robots="Panda", lean_step=False, seed=5)
    try:
        obs, _, obs_generic = lean.reset(), gym_twin.reset(), generic.reset()
        np.testing.assert_array_equal(_dict_state(obs), gym_twin.state_vector())
        np.testing.assert_array_equal(_dict_state(obs_generic), generic.state_vector())
        for a in actions:
            obs, *_ = lean.step(a)
            vec, *_ = gym_twin.step_vector(a)
            np.testing.assert_allclose(_dict_state(obs), vec, rtol=0, atol=1e-12)
            obs_generic, *_ = generic.step(a)
            got = _dict_state(obs_generic)
            mujoco.mj_forward(generic._mj_model, generic._mj_data)
            np.testing.assert_allclose(got, generic.state_vector(), rtol=0, atol=1e-12)
        assert np.abs(vec[14:21]).max() > 0.01  # the arm moved: a stale state would have shown
    finally:
        for env in (lean, gym_twin, generic):
            env.close()


def _numpy_state(env) -> np.ndarray:
    """The state as one numpy assignment per block (the code before tasks/compiled.py)."""
    m, d = env._mj_model, env._mj_data
    s, quat, vel6 = np.zeros(STATE_DIM), np.zeros(4), np.zeros(6)
    q = d.qpos[env._arm_qpos]
    s[0:7], s[7:14], s[14:21] = np.sin(q), np.cos(q), d.qvel[env._arm_dof]
    s[21:23] = env._finger_qpos_view
    site = env._grip_site
    s[23:26] = d.site_xpos[site]
    mujoco.mju_mat2Quat(quat, d.site_xmat[site])
    s[26:29], s[29] = quat[1:], quat[0]
    mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, site, vel6, 0)
    s[30:33], s[33:36] = vel6[3:], vel6[:3]
    body = env._object_body
    s[36:39], s[39:42], s[42] = d.xpos[body], d.xquat[body][1:], d.xquat[body][0]
    s[43:46] = d.site_xpos[site] - d.xpos[body]
    return s


def test_compiled_state_and_reward_inputs_are_numpys_bit_for_bit(make_env):
    """tasks/compiled.py: the state, the band flags, the distance and both mean |.| equal the numpy code's to the bit."""
    for task in ("PandaGraspCube", "PandaGraspAnyObject"):
        env = make_env(task, seed=3)
        rng = np.random.default_rng(4)
        flagged = 0
        for t in range(250):
            env.step_vector(rng.uniform(-1.2, 1.2, 8))
            s = env.state_vector()
            assert np.array_equal(s, _numpy_state(env)), f"{task}: state differs at step {t}"
            q, low, high, band = env._arm_qpos_view, env._joint_low, env._joint_high, env._joint_band
            flags = np.empty(7, dtype=bool)
            distance, mean_qacc, mean_velocity, finite = reward_inputs(s, env._qacc_view, env._arm_qacc_view, q, low, high, band, flags)
            assert np.array_equal(flags, R.inside_band(q, low, high, band))
            dx, dy, dz = s[43:46].tolist()
            assert distance == math.sqrt(dx * dx + dy * dy + dz * dz)
            assert mean_qacc == R.mean_abs(env._arm_qacc_view)
            assert mean_velocity == R.mean_abs(s[30:36])
            assert finite is bool(np.all(np.isfinite(env._qacc_view)))
            flagged += int(flags.any())
        assert flagged > 10, f"{task}: the check must see joints in their band"
        bad = env._qacc_view.copy()
        bad[-1] = np.inf
        assert not reward_inputs(s, bad, env._arm_qacc_view, q, low, high, band, flags)[3], "an infinite qacc must count as unstable"


@pytest.mark.parametrize("lean_step", [True, False])
def test_an_observables_sampling_rate_holds_as_in_any_robosuite_env(lean_step):
    """robosuite's observables API: at control_freq / 5 an observable gives a new value every 5th step (before,
    every step forced a fresh sample whatever the rate); the control-rate ones stay fresh at every step."""
    import robosuite

    env = robosuite.make("PandaGraspCube", robots="Panda", has_renderer=False, has_offscreen_renderer=False, use_camera_obs=False,
                         lean_step=lean_step)
    try:
        env.modify_observable("robot0_eef_pos", "sampling_rate", env.control_freq / 5)
        env.reset()
        slow, fresh = [], []
        for _ in range(10):
            obs, *_ = env.step(np.r_[np.full(7, 0.5), 0.0])
            slow.append(obs["robot0_eef_pos"].copy())
            fresh.append(np.array_equal(obs["robot0_joint_vel"], env.state_vector()[STATE_LAYOUT["joint_vel"]]))
        changes = sum(not np.array_equal(a, b) for a, b in zip(slow, slow[1:]))
        assert changes == 2  # new values at steps 5 and 10 only (the arm moves at every step)
        assert all(fresh)
    finally:
        env.close()
