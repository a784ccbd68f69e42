"""Evaluation-time perturbations: latency, sensing errors, object mass and grasp friction."""

import numpy as np
import pytest

from rs_panda_grasp import rollout
from rs_panda_grasp.evaluate import evaluate, main
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.perturbations import HOLD_ACTION, Perturbations, PerturbedPolicy
from rs_panda_grasp.tasks.dynamics import finger_geoms, object_bodies
from rs_panda_grasp.policies import ScriptedPolicy
from rs_panda_grasp.tasks.state import ACTION_DIM, STATE_DIM, STATE_LAYOUT


class Recorder:
    """A policy that answers call k with the action k * 0.01 everywhere and keeps what it saw."""

    def __init__(self):
        self.seen = []

    def reset(self, env):
        self.seen.clear()

    def __call__(self, obs):
        self.seen.append(np.array(obs))
        return np.full(ACTION_DIM, 0.01 * len(self.seen))


def test_defaults_change_nothing_and_bad_values_are_named():
    policy = Recorder()
    assert Perturbations.parse({}).wrap(policy, 3) is policy
    assert Perturbations.parse(None).as_dict() == {}
    with pytest.raises(ValueError, match="unknown perturbation.*latency.*valid: action_delay"):
        Perturbations.parse({"latency": 2})
    for bad in ({"action_delay": -1}, {"action_delay": 1.5}, {"action_delay": True}):
        with pytest.raises(ValueError, match="action_delay"):
            Perturbations.parse(bad)
    for name, value in (("object_mass_scale", 0.0), ("grasp_friction_scale", -1.0), ("object_position_noise", -0.01),
                        ("joint_velocity_noise", float("nan")), ("object_position_bias", "1cm")):
        with pytest.raises(ValueError, match=name):
            Perturbations.parse({name: value})
    assert Perturbations.parse({"action_delay": 2, "object_mass_scale": 2}).as_dict() == {"action_delay": 2, "object_mass_scale": 2.0}


def test_action_delay_applies_the_action_chosen_k_steps_before():
    inner = Recorder()
    policy = Perturbations.parse({"action_delay": 3}).wrap(inner, 0)
    policy.reset(None)
    applied = [policy(np.zeros(STATE_DIM)) for _ in range(6)]
    for k in range(3):  # nothing has arrived yet: the arm holds, the gripper stays open
        np.testing.assert_array_equal(applied[k], HOLD_ACTION)
    for k in range(3, 6):
        np.testing.assert_allclose(applied[k], 0.01 * (k - 2))
    policy.reset(None)  # a new episode starts with an empty pipe again
    np.testing.assert_array_equal(policy(np.zeros(STATE_DIM)), HOLD_ACTION)


def test_object_position_errors_move_the_object_blocks_together_and_nothing_else():
    obs = np.arange(STATE_DIM, dtype=np.float32)
    obj, rel = STATE_LAYOUT["object_pos"], STATE_LAYOUT["gripper_to_object_pos"]
    others = np.ones(STATE_DIM, dtype=bool)
    others[obj] = others[rel] = False

    def seen(options, seed, steps=4):
        inner = Recorder()
        policy = Perturbations.parse(options).wrap(inner, seed)
        policy.reset(None)
        for _ in range(steps):
            policy(obs)
        return np.array(inner.seen)

    bias = seen({"object_position_bias": 0.02}, seed=7)
    shift = bias[:, obj] - obs[obj]
    assert np.allclose(shift, shift[0], atol=1e-6)  # one offset for the whole episode
    assert 0 < np.abs(shift[0, :2]).max() <= 0.02 and abs(shift[0, 2]) < 1e-6  # in x and y only
    np.testing.assert_allclose(bias[:, rel] - obs[rel], -shift, atol=1e-5)  # grip site minus the seen object
    np.testing.assert_array_equal(bias[:, others], np.broadcast_to(obs[others], bias[:, others].shape))
    assert not np.allclose(seen({"object_position_bias": 0.02}, seed=8)[0, obj], bias[0, obj])  # per-episode draws

    noise = seen({"object_position_noise": 0.005}, seed=7, steps=200)
    steps = noise[:, obj] - obs[obj]
    assert 0.004 < steps.std() < 0.006 and not np.allclose(steps[0], steps[1])  # fresh every step
    np.testing.assert_array_equal(noise, seen({"object_position_noise": 0.005}, seed=7, steps=200))  # the seed's draws


def test_joint_velocity_noise_reaches_the_velocity_block_only():
    inner = Recorder()
    policy = Perturbations.parse({"joint_velocity_noise": 0.1}).wrap(inner, 1)
    policy.reset(None)
    obs = np.zeros(STATE_DIM)
    for _ in range(100):
        policy(obs)
    seen = np.array(inner.seen)
    vel = STATE_LAYOUT["joint_vel"]
    assert 0.08 < seen[:, vel].std() < 0.12
    rest = np.ones(STATE_DIM, dtype=bool)
    rest[vel] = False
    assert not seen[:, rest].any()


@pytest.mark.parametrize("task", ["PandaGraspCube", "PandaGraspAnyObject"])
def test_mass_scale_weighs_on_the_table_in_mujoco(task, object_support_force):
    forces = []
    for scale in (1.0, 3.0):
        env = make_task(task, {})
        before = env._mj_model.body_mass[object_bodies(env)].copy()
        Perturbations.parse({"object_mass_scale": scale}).apply_dynamics(env)
        np.testing.assert_allclose(env._mj_model.body_mass[object_bodies(env)], scale * before)
        rollout.reset_episode(env, seed=0)
        for _ in range(100):  # the arm holds still, the object settles on the table
            env.step_vector(HOLD_ACTION)
        forces.append(object_support_force(env))
        env.close()
    assert forces[0] > 0.5  # the 6 cm cube (0.216 kg) or the drawn object rests on the table
    assert forces[1] / forces[0] == pytest.approx(3.0, rel=0.02)


def test_grasp_friction_scales_object_and_finger_geoms_and_a_slippery_grasp_drops():
    env = make_task("PandaGraspCube", {})
    m = env._mj_model
    grasp = np.isin(m.geom_bodyid, object_bodies(env)) | finger_geoms(env)
    before = m.geom_friction.copy()
    Perturbations.parse({"grasp_friction_scale": 0.01}).apply_dynamics(env)
    np.testing.assert_allclose(m.geom_friction[grasp, 0], 0.01 * before[grasp, 0])
    np.testing.assert_array_equal(m.geom_friction[~grasp], before[~grasp])  # the table, the arm: unchanged
    np.testing.assert_array_equal(m.geom_friction[:, 1:], before[:, 1:])
    assert not rollout.run_episode(env, ScriptedPolicy(), seed=0).success  # the cube slips out of the pads
    env.close()
    assert rollout.run_episode(make_task("PandaGraspCube", {}), ScriptedPolicy(), seed=0).success


def test_dynamics_perturbations_refuse_a_hard_reset():
    with pytest.raises(ValueError, match="hard_reset"):
        evaluate("zero", "PandaGraspCube", {"hard_reset": True}, episodes=1, workers=1, perturbations={"object_mass_scale": 2.0})


def test_evaluate_records_the_perturbations_and_they_change_the_episode(tmp_path, capsys):
    plain = evaluate("scripted", "PandaGraspCube", {"horizon": 450}, episodes=1, workers=1)
    late = evaluate("scripted", "PandaGraspCube", {"horizon": 450}, episodes=1, workers=1, perturbations={"action_delay": 2})
    assert plain["perturbations"] == {} and late["perturbations"] == {"action_delay": 2}
    assert late["success_rate"] == 1.0 and late["mean_return"] != plain["mean_return"]
    assert main(["scripted", "--episodes", "1", "--workers", "1", "--perturb", "action_delay=-2"]) == 2
    assert "action_delay must be a non-negative integer" in capsys.readouterr().err
    assert main(["scripted", "--episodes", "1", "--workers", "1", "--perturb", "action_delay"]) == 2
    assert "perturbation 'action_delay' must look like key=value" in capsys.readouterr().err


def test_perturbed_policy_keeps_the_inner_policy_name():
    inner = ScriptedPolicy()
    wrapped = PerturbedPolicy(inner, Perturbations(action_delay=1), np.random.default_rng(0))
    assert wrapped.name == "scripted"


def test_stress_table_compares_each_condition_with_the_unperturbed_cell(tmp_path, capsys):
    from rs_panda_grasp.stress import main as stress_main

    out = tmp_path / "stress"
    assert stress_main(["scripted", "--env", "PandaGraspCube", "--episodes", "1", "--workers", "1",
                        "--conditions", "none", "delay_20ms", "--out", str(out)]) == 0
    text = (out / "stress.md").read_text()
    assert "| none | - | 1/1 |" in text
    assert "| delay_20ms | action_delay=5 | 0/1 |" in text and "| -1 | grasped not lifted 1 |" in text
    assert sorted(p.name for p in out.iterdir()) == ["delay_20ms.json", "none.json", "stress.md"]
    capsys.readouterr()
    assert stress_main(["scripted", "--conditions", "none", "gravity_x2"]) == 2
    assert "unknown condition(s) gravity_x2; valid: none, delay_4ms" in capsys.readouterr().err
    assert stress_main(["scripted", "--conditions", "none", "--workers", "0", "--out", str(tmp_path / "w")]) == 2
    assert "workers must be >= 1" in capsys.readouterr().err and not (tmp_path / "w").exists()


def test_stress_table_adds_the_successes_per_object_on_a_mixed_scene():
    """Built from evaluate's summaries: the per-object column appears only when the results carry
    per_object (a mixed scene), and names each object's successes in the row's own numbers."""
    from rs_panda_grasp.evaluate import summarise
    from rs_panda_grasp.stress import table

    def episode(obj, success, seed):
        return {"seed": seed, "start": str(seed), "success": success, "return": float(seed), "success_steps": 0,
                "near_limit_fraction": 0.0, "near_limit_fraction_per_joint": [0.0] * 7, "mean_abs_qacc": 0.0,
                "torque_smoothness": 0.0, "collision_steps": 0, "time_to_first_lift": None,
                "failure": None if success else "never_grasped", **({"object": obj} if obj else {})}

    none = {**summarise([episode("cube", True, 1), episode("cylinder", True, 2), episode("cube", True, 3)]), "perturbations": {}}
    slip = {**summarise([episode("cube", False, 1), episode("cylinder", True, 2), episode("cube", True, 3)]),
            "perturbations": {"grasp_friction_scale": 0.1}}
    text = table({"none": none, "friction_x0.1": slip})
    assert text.splitlines()[0].endswith("| failures | per object |")
    assert "| none | - | 3/3 |" in text and text.splitlines()[2].endswith("| - | cube 2/2, cylinder 1/1 |")
    assert text.splitlines()[3].endswith("| -1 | never grasped 1 | cube 1/2, cylinder 1/1 |")
    one = {**summarise([episode(None, True, 1)]), "perturbations": {}}
    assert "per object" not in table({"none": one})  # a one-object task: the columns as before
