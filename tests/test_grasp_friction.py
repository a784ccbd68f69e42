"""The per-episode grasp friction (task option grasp_friction_range): draws, geoms, composition, physics."""

import numpy as np
import pytest
import robosuite

from rs_panda_grasp import rollout
from rs_panda_grasp.evaluate import evaluate, summarise
from rs_panda_grasp.evaluate_format import format_result
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.perturbations import Perturbations
from rs_panda_grasp.policies import ScriptedPolicy
from rs_panda_grasp.tasks.dynamics import finger_geoms, grasp_geoms, object_bodies

R_OPTIONS = {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02}


@pytest.mark.parametrize("value", [[1.0, 0.1], [0.0, 1.0], [0.005, 1.0], [0.1], [0.1, float("inf")], "slippery", 0.5])
def test_a_bad_range_is_refused_with_its_name(value):
    with pytest.raises(ValueError, match="grasp_friction_range must be None or two factors"):
        robosuite.make("PandaGraspCube", robots="Panda", grasp_friction_range=value)


def test_each_episode_scales_only_the_grasp_geoms_by_a_draw_in_the_range():
    plain = make_task("PandaGraspAnyObject", R_OPTIONS)
    nominal = plain._mj_model.geom_friction.copy()
    env = make_task("PandaGraspAnyObject", {**R_OPTIONS, "grasp_friction_range": [0.1, 1.0]})
    grasp = grasp_geoms(env)
    fingers = finger_geoms(env)
    assert grasp.sum() > fingers.sum() > 0  # the fingers and every candidate object
    assert not grasp[env._is_robot & ~fingers].any()  # not the arm, the hand's housing
    assert not grasp[~env._is_robot & ~np.isin(env._mj_model.geom_bodyid, object_bodies(env))].any()  # not the table
    scales = []
    for seed in range(40):
        rollout.reset_episode(env, seed)
        scale = env.grasp_friction.scale
        scales.append(scale)
        friction = env._mj_model.geom_friction
        np.testing.assert_allclose(friction[grasp, 0], scale * nominal[grasp, 0], rtol=1e-15)
        np.testing.assert_array_equal(friction[~grasp], nominal[~grasp])
        np.testing.assert_array_equal(friction[:, 1:], nominal[:, 1:])  # torsional and rolling untouched
    logs = np.log(scales)
    assert np.all((0.1 <= np.array(scales)) & (np.array(scales) <= 1.0))
    # log-uniform over [ln 0.1, 0]: std 0.66; draws on both sides of the log-midpoint (0.316)
    assert 0.45 < logs.std() < 0.85 and (logs < np.log(0.316)).sum() >= 10 and (logs > np.log(0.316)).sum() >= 10
    plain.close()
    env.close()


def test_the_draw_is_the_seeds_and_leaves_the_starts_as_they_were():
    plain = make_task("PandaGraspAnyObject", R_OPTIONS)
    env = make_task("PandaGraspAnyObject", {**R_OPTIONS, "grasp_friction_range": [0.1, 1.0]})
    scales = []
    for seed in (3, 17, 3):
        rollout.reset_episode(plain, seed)
        rollout.reset_episode(env, seed)
        assert env.active_family == plain.active_family
        np.testing.assert_array_equal(env._mj_data.qpos, plain._mj_data.qpos)  # joints, object, fingers
        scales.append(env.grasp_friction.scale)
    assert scales[0] == scales[2] != scales[1]  # seed 3 again: the same factor
    plain.close()
    env.close()


def test_a_stress_friction_scale_composes_with_the_per_episode_draw():
    env = make_task("PandaGraspCube", {"grasp_friction_range": [0.2, 0.8]})
    grasp = grasp_geoms(env)
    rollout.reset_episode(env, 5)
    nominal = env._mj_model.geom_friction[grasp, 0] / env.grasp_friction.scale
    Perturbations.parse({"grasp_friction_scale": 0.5}).apply_dynamics(env)
    for seed in (6, 7):
        rollout.reset_episode(env, seed)
        np.testing.assert_allclose(env._mj_model.geom_friction[grasp, 0], 0.5 * env.grasp_friction.scale * nominal, rtol=1e-12)
    env.close()


def test_the_draw_reaches_the_physics():
    # a hundredth of the friction in every episode: the scripted grasp lets the cube slip out of its pads
    slippery = make_task("PandaGraspCube", {"grasp_friction_range": [0.01, 0.01]})
    assert not rollout.run_episode(slippery, ScriptedPolicy(), seed=0).success
    slippery.close()
    # a factor of exactly 1 is the model itself: the same episode to the bit
    same, plain = make_task("PandaGraspCube", {"grasp_friction_range": [1.0, 1.0]}), make_task("PandaGraspCube", {})
    a, b = (rollout.run_episode(env, ScriptedPolicy(), seed=0) for env in (same, plain))
    assert a.success and a.ret == b.ret and a.success_steps == b.success_steps
    same.close()
    plain.close()


def test_evaluate_records_each_episodes_factor_and_groups_successes_by_it():
    options = {"horizon": 30, "grasp_friction_range": [0.05, 1.0]}
    result = evaluate("zero", "PandaGraspCube", options, episodes=3, seed=11, workers=1)
    env = make_task("PandaGraspCube", options)
    for episode in result["per_episode"]:
        rollout.reset_episode(env, episode["seed"])
        assert episode["grasp_friction_scale"] == env.grasp_friction.scale
    env.close()
    assert sum(row["episodes"] for row in result["per_friction"].values()) == 3
    assert "grasp friction x" in format_result(result)
    assert "per_friction" not in evaluate("zero", "PandaGraspCube", {"horizon": 30}, episodes=1, workers=1)
    # the bins: a tenth to a fifth, a fifth to a half, a half and up; successes counted in each
    made = [dict(e, grasp_friction_scale=f, success=w) for e, f, w in
            zip(result["per_episode"] * 2, (0.1, 0.19, 0.2, 0.49, 0.5, 1.0), (True, False, True, True, False, False))]
    assert summarise(made)["per_friction"] == {
        "<0.2": {"episodes": 2, "successes": 1}, "0.2-0.5": {"episodes": 2, "successes": 2}, ">=0.5": {"episodes": 2, "successes": 0}}
