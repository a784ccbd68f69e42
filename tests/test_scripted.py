"""A Jacobian-based scripted grasp proves the task solvable and success detected."""

import numpy as np
import pytest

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


def test_funnel_ceiling_holds_a_hand_off_the_cubes_axis_above_its_top_edge():
    # seed 424244, the 6 cm cube on R: the smoothing stage's teacher starts down 9 cm off the cube's axis
    # and, with the funnel's floor capped at the 3 cm approach height, comes down still 2 cm off it; a
    # fingertip lands on the top edge and tips the cube. A higher ceiling holds the hand until it is over.
    teacher = {"descend_funnel": 4.0, "approach_height": 0.03, "descend_cone": 0.6, "max_speed": 0.25,
               "brake_deceleration": 2.0, "joint_acceleration_limit": 4.0}

    def tipped_before_grasp(**extra) -> bool:
        from rs_panda_grasp.policies import TeacherPolicy

        env = make_task("PandaGraspCube", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02})
        policy = TeacherPolicy(limit_push=2.0, **teacher, **extra)  # stateless, holding q0's hand rotation
        rest, seen = None, {"tipped": False}

        def watch(step) -> None:
            nonlocal rest
            z = float(env._mj_data.xpos[env._object_body][2])
            rest = z if rest is None else rest
            if not all(env.finger_contacts()) and policy.script.stage in ("approach", "descend"):
                seen["tipped"] |= z - rest > 0.005

        rollout.run_episode(env, policy, 424244, on_step=watch)
        env.close()
        return seen["tipped"]

    assert tipped_before_grasp()
    assert not tipped_before_grasp(funnel_ceiling=0.08)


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


def test_far_speed_gain_lets_a_far_hand_exceed_max_speed_and_brakes_it_the_same_near_the_target():
    # far: max(max_speed, gain * d); near: the braking cap sqrt(2 a d) as without it; off (0): max_speed
    slow = ScriptedGrasp(max_speed=0.25, brake_deceleration=2.0)
    fast = ScriptedGrasp(max_speed=0.25, brake_deceleration=2.0, far_speed_gain=1.5)
    assert slow.speed_cap(0.3) == 0.25
    assert np.isclose(fast.speed_cap(0.3), 0.45)
    assert fast.speed_cap(0.1) == 0.25  # 1.5 * 0.1 < max_speed
    assert fast.speed_cap(0.005) == slow.speed_cap(0.005) == np.sqrt(2 * 2.0 * 0.005)
    # and the teacher reaches a far start's cube sooner
    env = make_task("PandaGraspCube", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02})
    first_close = {}
    for gain in (0.0, 1.5):
        from rs_panda_grasp.policies import TeacherPolicy

        policy = TeacherPolicy(limit_push=2.0, descend_funnel=4.0, approach_height=0.03, descend_cone=0.6, max_speed=0.25,
                               brake_deceleration=2.0, joint_acceleration_limit=4.0, far_speed_gain=gain)
        stages: list[str] = []
        rollout.run_episode(env, policy, 424250, on_step=lambda step: stages.append(policy.script.stage))
        first_close[gain] = stages.index("close") if "close" in stages else len(stages)
    env.close()
    assert first_close[1.5] < first_close[0.0] - 20


def test_lift_speed_caps_the_hands_rise_and_not_the_approach():
    env = make_task("PandaGraspCube", {"horizon": 600})
    rises: dict[float, list[float]] = {}
    approach_peak: dict[float, float] = {}
    for cap in (0.0, 0.1):
        script = ScriptedGrasp(lift_speed=cap)
        heights: list[tuple[str, float]] = []
        rollout.run_episode(env, script, 424242, on_step=lambda step: heights.append((script.stage, float(env._mj_data.site_xpos[env._grip_site][2]))))
        speeds = [(b - a) / env.control_timestep for (_, a), (s, b) in zip(heights, heights[1:])]
        rises[cap] = [v for (s, _), v in zip(heights[1:], speeds) if s == "lift"]
        approach_peak[cap] = max(abs(v) for (s, _), v in zip(heights[1:], speeds) if s == "approach")
    env.close()
    assert max(rises[0.0]) > 0.2  # the hand lifts at up to max_speed (0.5 m/s) without the cap
    assert 0.07 < max(rises[0.1]) <= 0.1 + 1e-3  # with it, it rises at no more than 0.1 m/s
    assert approach_peak[0.1] == approach_peak[0.0]  # the other stages are untouched


def test_roll_weights_solve_the_same_hand_motion_at_the_least_weighted_joint_norm(cube_env):
    # 6 task rows on 7 joints: the weights pick the solution along the one redundant direction that
    # minimises sum(qdot_i^2 / w_i); a roll joint weighted down alone moves less
    import mujoco

    from rs_panda_grasp.scripted import FOREARM_ROLL, UPPER_ARM_ROLL

    cube_env.reset()
    sideways = np.array([0.0, 0.2, -0.1])  # the hand's velocity (m/s): sideways and down
    qdot = {}
    for weights in ((1.0, 1.0), (0.1, 0.2), (0.1, 1.0), (1.0, 0.2)):
        script = ScriptedGrasp(upper_arm_roll_weight=weights[0], forearm_roll_weight=weights[1])
        script.reset(cube_env)
        qdot[weights] = script._joint_velocity(sideways)
    m, d = cube_env._mj_model, cube_env._mj_data
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jacp, jacr, cube_env._grip_site)
    for q in qdot.values():  # each solves the hand's task to within the damping (orientation held: no rotation)
        np.testing.assert_allclose(jacp[:, cube_env._arm_dof] @ q, sideways, atol=5e-3)
        np.testing.assert_allclose(jacr[:, cube_env._arm_dof] @ q, 0.0, atol=1e-2)

    def weighted_norm(q: np.ndarray, weights: tuple[float, float]) -> float:
        w = np.ones(7)
        w[[UPPER_ARM_ROLL, FOREARM_ROLL]] = weights
        return float(np.sum(q**2 / w))

    both = (0.1, 0.2)
    assert weighted_norm(qdot[both], both) < 0.98 * weighted_norm(qdot[(1.0, 1.0)], both)
    plain = qdot[(1.0, 1.0)]
    assert abs(qdot[(0.1, 1.0)][UPPER_ARM_ROLL]) < 0.5 * abs(plain[UPPER_ARM_ROLL])
    assert abs(qdot[(1.0, 0.2)][FOREARM_ROLL]) < 0.6 * abs(plain[FOREARM_ROLL])


def test_shoulder_lift_raises_the_hand_with_one_joint_and_fewer_reversals():
    # the lift by the shoulder alone: every other joint's command is zero (no limit push here), the
    # hand still rises at the lift speed and the cube is lifted; summed over the arm, the joints'
    # velocity changes during the lift (their L1 acceleration) are smaller than the whole arm's
    from rs_panda_grasp.scripted import SHOULDER

    env = make_task("PandaGraspCube", {"horizon": 600})
    lift_actions: dict[bool, list[np.ndarray]] = {}
    variation: dict[bool, float] = {}
    peak_rise: dict[bool, float] = {}
    for shoulder in (False, True):
        script = ScriptedGrasp(lift_speed=0.15, shoulder_lift=shoulder)
        trace: list[tuple[str, np.ndarray, np.ndarray, float]] = []
        actions: list[np.ndarray] = []

        class Recording:
            def reset(self, env, script=script) -> None:
                script.reset(env)

            def __call__(self, obs, script=script, actions=actions) -> np.ndarray:
                actions.append(script(obs))
                return actions[-1]

        def watch(step, script=script, trace=trace, actions=actions) -> None:
            d = env._mj_data
            trace.append((script.stage, actions[-1], d.qvel[env._arm_dof].copy(), float(d.site_xpos[env._grip_site][2])))

        episode = rollout.run_episode(env, Recording(), 424242, on_step=watch)
        assert episode.success, f"shoulder_lift={shoulder} did not lift the cube"
        lifting = [k for k, (stage, *_) in enumerate(trace) if stage == "lift"]
        assert len(lifting) > 50
        lift_actions[shoulder] = [trace[k][1] for k in lifting]
        variation[shoulder] = float(sum(np.abs(trace[k][2] - trace[k - 1][2]).sum() for k in lifting))
        peak_rise[shoulder] = max((trace[k][3] - trace[k - 1][3]) / env.control_timestep for k in lifting)
    env.close()
    others = [j for j in range(7) if j != SHOULDER]
    assert all(np.all(a[others] == 0.0) and a[SHOULDER] != 0.0 for a in lift_actions[True])
    assert any(np.count_nonzero(a[:7]) > 1 for a in lift_actions[False])
    assert 0.1 < peak_rise[True] <= 0.15 + 5e-3
    assert variation[True] < 0.8 * variation[False]


def test_roll_weights_also_shape_the_clamped_solution(cube_env):
    # with limit_clamp the joints inside the margin move at the push velocity alone and the hand's task
    # is solved on the others, a damped least squares: the roll weights apply to that solve as well.
    # Its free part minimises |J_free q - b|^2 + damping * sum(q_i^2 / w_i): the weighted solution
    # scores lower on its own objective than the unweighted one, the unweighted lower on the plain one
    import mujoco

    from rs_panda_grasp.scripted import FOREARM_ROLL, UPPER_ARM_ROLL

    cube_env.reset()
    sideways = np.array([0.0, 0.2, -0.1])
    both = (0.1, 0.2)
    qdot, clamped, script = {}, {}, {}
    for weights in ((1.0, 1.0), both):
        script[weights] = ScriptedGrasp(limit_push=1.0, limit_clamp=True, upper_arm_roll_weight=weights[0], forearm_roll_weight=weights[1])
        script[weights].reset(cube_env)
        clamped[weights] = script[weights]._away_from_limits() != 0.0
        qdot[weights] = script[weights]._joint_velocity(sideways)
    fixed = clamped[(1.0, 1.0)]
    assert fixed.any()  # q0's elbow sits inside the push margin
    np.testing.assert_array_equal(fixed, clamped[both])
    np.testing.assert_allclose(qdot[(1.0, 1.0)][fixed], qdot[both][fixed])
    assert not np.allclose(qdot[(1.0, 1.0)], qdot[both], atol=1e-3)

    m, d = cube_env._mj_model, cube_env._mj_data
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jacp, jacr, cube_env._grip_site)
    J = np.vstack([jacp[:, cube_env._arm_dof], jacr[:, cube_env._arm_dof]])
    R = d.site_xmat[cube_env._grip_site].reshape(3, 3)
    rot = script[both]
    twist = np.concatenate([sideways, rot.orientation_gain * 0.5 * sum(np.cross(R[:, i], rot.hold_rot[:, i]) for i in range(3))])
    fixed_part = np.where(fixed, qdot[both], 0.0)
    target = twist - J @ fixed_part

    def objective(q: np.ndarray, weights: tuple[float, float]) -> float:
        w = np.ones(7)
        w[[UPPER_ARM_ROLL, FOREARM_ROLL]] = weights
        free = np.where(fixed, 0.0, q)
        return float(np.sum((J @ free - target) ** 2) + rot.damping * np.sum(free**2 / w))

    assert objective(qdot[both], both) < objective(qdot[(1.0, 1.0)], both)
    assert objective(qdot[(1.0, 1.0)], (1.0, 1.0)) < objective(qdot[both], (1.0, 1.0))


@pytest.mark.parametrize(
    "options, problem",
    [
        ({"max_speed": 0.0}, "max_speed must be > 0"),
        ({"forearm_roll_weight": -0.2}, "forearm_roll_weight must be > 0"),
        ({"brake_deceleration": -2.0}, "brake_deceleration must be >= 0"),
        ({"close_steps": -1}, "close_steps must be >= 0"),
        ({"approach_height": float("inf")}, "approach_height must be a finite number"),
        ({"limit_margin": 0.5}, "limit_margin is a fraction"),
    ],
)
def test_teacher_options_out_of_range_are_named(options, problem):
    with pytest.raises(ValueError, match=problem):
        ScriptedGrasp(**options)


def test_teacher_options_in_range_are_accepted_grasp_depth_may_be_negative():
    script = ScriptedGrasp(grasp_depth=-0.02, far_speed_gain=0.0, limit_margin=0.22, brake_deceleration=2.0)
    assert script.option_problem() is None and script.grasp_depth == -0.02
