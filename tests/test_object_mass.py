"""The per-episode object mass (task option object_mass_range): draws, bodies, composition, physics."""

import mujoco
import numpy as np
import pytest
import robosuite

from rs_panda_grasp import rollout
from rs_panda_grasp.evaluate import evaluate, summarise
from rs_panda_grasp.evaluate_format import format_result
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.perturbations import HOLD_ACTION, Perturbations
from rs_panda_grasp.policies import ScriptedPolicy
from rs_panda_grasp.tasks.dynamics import object_bodies

R_OPTIONS = {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02}


@pytest.mark.parametrize("value", [[4.0, 0.5], [0.0, 1.0], [0.5, 20.0], [2.0], [0.5, float("nan")], "heavy", 2.0])
def test_a_bad_range_is_refused_with_its_name(value):
    with pytest.raises(ValueError, match="object_mass_range must be None or two factors"):
        robosuite.make("PandaGraspCube", robots="Panda", object_mass_range=value)


def test_each_episode_scales_only_the_objects_mass_and_inertia_and_the_derived_constants():
    plain = make_task("PandaGraspAnyObject", R_OPTIONS)
    env = make_task("PandaGraspAnyObject", {**R_OPTIONS, "object_mass_range": [0.5, 4.0]})
    m, nominal = env._mj_model, plain._mj_model
    bodies = object_bodies(env)
    others = np.setdiff1d(np.arange(m.nbody), bodies)
    assert len(bodies) >= 4  # every candidate object
    scales = []
    for seed in range(40):
        rollout.reset_episode(env, seed)
        scale = env.object_mass.scale
        scales.append(scale)
        np.testing.assert_allclose(m.body_mass[bodies], scale * nominal.body_mass[bodies], rtol=1e-12)
        np.testing.assert_allclose(m.body_inertia[bodies], scale * nominal.body_inertia[bodies], rtol=1e-12)
        np.testing.assert_array_equal(m.body_mass[others], nominal.body_mass[others])  # the arm, the table
        # mj_setConst ran: the world's subtree mass (a derived constant) is the new total
        assert m.body_subtreemass[0] == pytest.approx(m.body_mass.sum(), rel=1e-12)
    logs = np.log(scales)
    assert np.all((0.5 <= np.array(scales)) & (np.array(scales) <= 4.0))
    # log-uniform over [ln 0.5, ln 4]: std 0.60; draws on both sides of the log-midpoint (1.41)
    assert 0.4 < logs.std() < 0.8 and (logs < np.log(1.41)).sum() >= 10 and (logs > np.log(1.41)).sum() >= 10
    plain.close()
    env.close()


def test_the_draw_is_the_seeds_and_leaves_the_starts_and_the_friction_draws_as_they_were():
    friction = {**R_OPTIONS, "grasp_friction_range": [0.1, 1.0]}
    before = make_task("PandaGraspAnyObject", friction)
    env = make_task("PandaGraspAnyObject", {**friction, "object_mass_range": [0.5, 4.0]})
    scales = []
    for seed in (3, 17, 3):
        rollout.reset_episode(before, seed)
        rollout.reset_episode(env, seed)
        assert env.active_family == before.active_family
        np.testing.assert_array_equal(env._mj_data.qpos, before._mj_data.qpos)  # joints, object, fingers
        assert env.grasp_friction.scale == before.grasp_friction.scale
        scales.append(env.object_mass.scale)
    assert scales[0] == scales[2] != scales[1]  # seed 3 again: the same factor
    before.close()
    env.close()


def test_a_new_mass_leaves_the_live_state_alone():
    env = make_task("PandaGraspCube", {})
    rollout.reset_episode(env, 0)
    for _ in range(20):
        env.step_vector(HOLD_ACTION)
    d = env._mj_data
    state = (d.qpos.copy(), d.qvel.copy(), d.time)
    env.object_mass.set_scale(3.0)
    np.testing.assert_array_equal(d.qpos, state[0])
    np.testing.assert_array_equal(d.qvel, state[1])
    assert d.time == state[2]
    env.close()


def test_a_stress_mass_scale_composes_with_the_per_episode_draw():
    env = make_task("PandaGraspCube", {"object_mass_range": [0.5, 2.0]})
    bodies = object_bodies(env)
    rollout.reset_episode(env, 5)
    nominal = env._mj_model.body_mass[bodies] / env.object_mass.scale
    Perturbations.parse({"object_mass_scale": 4.0}).apply_dynamics(env)
    for seed in (6, 7):
        rollout.reset_episode(env, seed)
        np.testing.assert_allclose(env._mj_model.body_mass[bodies], 4.0 * env.object_mass.scale * nominal, rtol=1e-12)
    env.close()


def test_the_draw_weighs_on_the_table_and_a_factor_of_one_is_the_model(object_support_force):
    forces = {}
    for factor in (1.0, 3.0):
        env = make_task("PandaGraspCube", {"object_mass_range": [factor, factor]})
        rollout.reset_episode(env, seed=0)
        for _ in range(100):  # the arm holds still, the cube settles on the table
            env.step_vector(HOLD_ACTION)
        forces[factor] = object_support_force(env)
        env.close()
    assert forces[1.0] == pytest.approx(0.216 * 9.81, rel=0.05)  # the 6 cm cube's weight
    assert forces[3.0] / forces[1.0] == pytest.approx(3.0, rel=0.02)
    same, plain = make_task("PandaGraspCube", {"object_mass_range": [1.0, 1.0]}), make_task("PandaGraspCube", {})
    a, b = (rollout.run_episode(env, ScriptedPolicy(), seed=0) for env in (same, plain))
    assert a.success and a.ret == b.ret and a.success_steps == b.success_steps  # the same episode to the bit
    same.close()
    plain.close()


def test_evaluate_records_each_episodes_factor_and_groups_successes_by_it():
    options = {"horizon": 30, "object_mass_range": [0.5, 4.0], "grasp_friction_range": [0.1, 1.0]}
    result = evaluate("zero", "PandaGraspCube", options, episodes=3, seed=11, workers=1)
    env = make_task("PandaGraspCube", options)
    for episode in result["per_episode"]:
        rollout.reset_episode(env, episode["seed"])
        assert episode["object_mass_scale"] == env.object_mass.scale
        assert episode["grasp_friction_scale"] == env.grasp_friction.scale
    env.close()
    assert sum(row["episodes"] for row in result["per_mass"].values()) == 3
    assert "object mass" in format_result(result) and "grasp friction x" in format_result(result)
    assert "per_mass" not in evaluate("zero", "PandaGraspCube", {"horizon": 30}, episodes=1, workers=1)
    # the bins: lighter than the model's, up to twice, twice and up; successes counted in each
    made = [dict(e, object_mass_scale=f, success=w) for e, f, w in
            zip(result["per_episode"] * 2, (0.5, 0.99, 1.0, 1.99, 2.0, 4.0), (True, False, True, True, False, False))]
    assert summarise(made)["per_mass"] == {
        "<1": {"episodes": 2, "successes": 1}, "1-2": {"episodes": 2, "successes": 2}, ">=2": {"episodes": 2, "successes": 0}}


def test_a_hard_reset_keeps_the_per_episode_mass():
    # a hard reset rebuilds the model every episode; the per-episode draw happens after it, so it is kept
    env = make_task("PandaGraspCube", {"object_mass_range": [2.0, 2.0], "hard_reset": True})
    rollout.reset_episode(env, 0)
    rollout.reset_episode(env, 1)
    cube = object_bodies(env)
    assert env._mj_model.body_mass[cube].sum() == pytest.approx(2 * 0.216, rel=0.02)
    assert mujoco.mj_getTotalmass(env._mj_model) == pytest.approx(env._mj_model.body_subtreemass[0])
    env.close()
