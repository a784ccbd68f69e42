"""A Jacobian-based scripted grasp proves the task solvable and success detected."""

import numpy as np

from rs_panda_grasp import rollout
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.scripted import ScriptedGrasp, nominal_hand_rotation, run_scripted_episode


def test_scripted_grasp_lifts_the_cube_and_succeeds(cube_env):
    result = run_scripted_episode(cube_env, ScriptedGrasp())
    assert result["success"], result
    assert result["max_object_height"] > 0.1
    assert result["success_steps"] > 50
    info = result["final_info"]
    assert info["left_finger_contact"] and info["right_finger_contact"] and info["phase"] == "lift"
    assert info["terms"]["lift_success"] == 1.0 and info["terms"]["lift_contact"] == 1.0


def test_scripted_grasp_without_lift_is_not_successful(cube_env):
    result = run_scripted_episode(cube_env, ScriptedGrasp(do_lift=False))
    assert result["final_stage"] == "hold"
    assert result["final_info"]["grasped"], "it does grasp the cube"
    assert not result["success"] and result["success_steps"] == 0
    assert result["max_object_height"] < 0.02


def _teacher_episode(env_name: str, options: dict, seed: int, **teacher) -> tuple[bool, np.ndarray]:
    """One episode of the stateless teacher (as DAgger labels with it); its success and its actions."""
    env = make_task(env_name, options)
    env.reset()
    script = ScriptedGrasp(hold_rotation=nominal_hand_rotation(env), stateless=True, limit_push=2.0, **teacher)
    actions: list[np.ndarray] = []

    class Recorded:
        def reset(self, task) -> None:
            script.reset(task)

        def __call__(self, obs: np.ndarray) -> np.ndarray:
            actions.append(script(obs))
            return actions[-1]

    episode = rollout.run_episode(env, Recorded(), seed)
    env.close()
    return episode.success, np.array(actions)


def test_descent_funnel_keeps_a_lagging_finger_off_the_tall_cubes_top_edge():
    # seed 424312, nominal cube with 2% joint noise: coming straight down 1 cm off the cube's axis,
    # a fingertip lands on the top edge, the grasp is 2 cm too high and slips at the lift
    noisy = {"joint_noise": 0.02}
    straight, _ = _teacher_episode("PandaGraspCube", noisy, 424312)
    funnel, _ = _teacher_episode("PandaGraspCube", noisy, 424312, descend_funnel=4.0)
    assert not straight and funnel


def test_descent_funnel_leaves_short_objects_alone():
    options = {"joint_noise": 0.02, "object_xy_range": [0.08, 0.08]}
    _, straight = _teacher_episode("PandaGraspCylinder", options, 424243)
    _, funnel = _teacher_episode("PandaGraspCylinder", options, 424243, descend_funnel=4.0)
    np.testing.assert_array_equal(straight, funnel)


def test_cylinder_stays_on_the_table_when_a_fingertip_presses_it():
    # Seed 424251 at the nominal spot: the first fingertip to touch the cylinder pressed it into the table
    # under robosuite's cylinder solref (0.01, 0.5): 18 mm deep at ~0 N, and it tipped out of the grasp.
    # With MuJoCo's default solref (tasks/cylinder.py) the same teacher episode lifts it.
    from rs_panda_grasp.tasks.cylinder import CONTACT_SOLREF

    env = make_task("PandaGraspCylinder", {})
    m = env.sim.model._model
    solrefs = {tuple(np.round(m.geom_solref[g], 6)) for g in range(m.ngeom) if env._is_object[g] and m.geom_contype[g]}
    env.close()
    assert solrefs == {CONTACT_SOLREF}
    lifted, _ = _teacher_episode("PandaGraspCylinder", {"object_xy_range": [0.01, 0.01]}, 424251, descend_funnel=4.0)
    assert lifted


def test_joint_acceleration_bound_holds_every_commanded_acceleration():
    # the velocity law accelerates joint i at k_v,i (ref_i - qdot_i): the bound caps that product on
    # every joint, the wrist's small gains included, and the motion it leaves is measurably gentler
    from rs_panda_grasp.controllers.joint_velocity import PAPER_KV

    env = make_task("PandaGraspCube", {"joint_noise": 0.02, "horizon": 150})
    env.reset()
    bound = 2.0
    script = ScriptedGrasp(hold_rotation=nominal_hand_rotation(env), stateless=True)
    vmax, arm = env._law.max_joint_velocity, env._arm_dof
    commanded: list[float] = []  # max_i k_v,i |ref_i - qdot_i| of each action
    measured: dict[float, float] = {}  # the joints' peak |qacc| over the episode

    class Recorded:
        def reset(self, task) -> None:
            script.reset(task)

        def __call__(self, obs: np.ndarray) -> np.ndarray:
            action = script(obs)
            commanded.append(float(np.max(np.array(PAPER_KV) * np.abs(action[:7] * vmax - env._mj_data.qvel[arm]))))
            return action

    for limit in (bound, 0.0):
        script.joint_acceleration_limit = limit
        peaks: list[float] = []
        if limit == 0.0:
            bounded_commands = list(commanded)
        rollout.run_episode(env, Recorded(), 424242, on_step=lambda step: peaks.append(float(np.max(np.abs(env._mj_data.qacc[arm])))))
        measured[limit] = max(peaks)
    env.close()
    assert max(bounded_commands) <= bound + 1e-9 and max(bounded_commands) > 0.9 * bound  # the bound binds, and holds
    assert measured[bound] < 1.05 * bound < 0.5 * measured[0.0], measured


def test_braking_caps_the_hands_speed_at_constant_deceleration(cube_env):
    # far from the target the cap is max_speed; within v^2 / 2a of it, sqrt(2 a d): the hand arrives
    # at a deceleration of a instead of the P law's exponential approach, and still grasps and lifts
    script = ScriptedGrasp(brake_deceleration=1.0)
    assert script.speed_cap(1.0) == script.max_speed
    assert np.isclose(script.speed_cap(0.02), np.sqrt(2 * 1.0 * 0.02))
    assert ScriptedGrasp().speed_cap(0.02) == ScriptedGrasp().max_speed
    assert run_scripted_episode(cube_env, script)["success"]
