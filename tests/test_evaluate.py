"""Evaluation metrics and JSON on built-in policies (checkpoint evaluation: test_checkpoints.py)."""

import json
from pathlib import Path

import numpy as np
import pytest

from rs_panda_grasp.evaluate import evaluate, main, summarise, wilson_interval
from rs_panda_grasp.evaluate_format import format_percent
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.policies import HELD_OUT_SEED
from rs_panda_grasp.scripted import nominal_hand_rotation


def test_wilson_interval_bounds():
    lo, hi = wilson_interval(10, 10)
    assert hi == 1.0 and 0.65 < lo < 0.75
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and 0.25 < hi < 0.35
    lo, hi = wilson_interval(5, 10)
    assert lo < 0.5 < hi


def test_success_rates_keep_their_half_percent():
    # 199/200 and 193/200 are 99.5% and 96.5%: rounded to whole percents they read as 100% and 96%
    assert format_percent(199 / 200) == "99.5"
    assert format_percent(193 / 200) == "96.5"
    assert format_percent(1.0) == "100" and format_percent(0.0) == "0"
    assert format_percent(28 / 30) == "93.3"


def test_scripted_and_zero_policies_score_as_expected(tmp_path):
    out = tmp_path / "eval.json"
    assert main(["scripted", "--episodes", "2", "--workers", "2", "--json", str(out), "--env-option", "horizon=450"]) == 0
    result = json.loads(out.read_text())
    assert result["episodes"] == 2 and result["success_rate"] == 1.0
    assert 0 < result["time_to_first_lift_mean_s"] < 450 / 250
    assert 0.0 <= result["joint_limit_step_percent"] <= 100.0
    assert len(result["joint_limit_step_percent_per_joint"]) == 7
    assert result["mean_abs_qacc"] > 0 and result["torque_smoothness"] > 0
    assert result["collision_steps"] == 0
    # by default episodes start at the held-out seed, not at 0..n_envs-1, where training's envs start
    assert [e["seed"] for e in result["per_episode"]] == [HELD_OUT_SEED, HELD_OUT_SEED + 1]
    assert main(["zero", "--episodes", "1", "--json", str(out), "--env-option", "horizon=50"]) == 0
    zero = json.loads(out.read_text())
    assert zero["success_rate"] == 0.0 and zero["time_to_first_lift_mean_s"] is None
    assert zero["success_rate_ci95"][0] == 0.0


def test_summarise_aggregates():
    eps = [
        {"success": True, "return": 10.0, "success_steps": 5, "near_limit_fraction": 0.5, "near_limit_fraction_per_joint": [0.5] + [0] * 6,
         "mean_abs_qacc": 1.0, "torque_smoothness": 0.1, "collision_steps": 2, "time_to_first_lift": 1.0},
        {"success": False, "return": 0.0, "success_steps": 0, "near_limit_fraction": 0.0, "near_limit_fraction_per_joint": [0] * 7,
         "mean_abs_qacc": 3.0, "torque_smoothness": 0.3, "collision_steps": 0, "time_to_first_lift": None},
    ]
    s = summarise(eps)
    assert s["success_rate"] == 0.5 and s["mean_return"] == 5.0
    assert s["joint_limit_step_percent"] == pytest.approx(25.0)
    assert s["joint_limit_step_percent_per_joint"][0] == pytest.approx(25.0)
    assert s["episodes_with_collision"] == 1 and s["time_to_first_lift_mean_s"] == 1.0
    assert s["failures"] == {"never_grasped": 0, "grasped_not_lifted": 0, "lifted_without_both_pads": 0}  # none recorded


def test_failures_are_told_apart_and_counted():
    from rs_panda_grasp.evaluate import failure_kind

    assert failure_kind(True, True, 0.2, 0.1) is None
    assert failure_kind(False, False, 0.004, 0.1) == "never_grasped"
    assert failure_kind(False, True, 0.05, 0.1) == "grasped_not_lifted"
    assert failure_kind(False, False, 0.4, 0.1) == "lifted_without_both_pads"  # held by a finger's body, flung, ...
    result = evaluate("zero", "PandaGraspCube", {"horizon": 30, "object_xy_range": [0.02, 0.02]}, episodes=2, seed=5, workers=1)
    assert [e["failure"] for e in result["per_episode"]] == ["never_grasped"] * 2
    assert result["failures"] == {"never_grasped": 2, "grasped_not_lifted": 0, "lifted_without_both_pads": 0}
    from rs_panda_grasp.evaluate_format import format_result

    assert "  failures           never grasped 2" in format_result(result).splitlines()
    scripted = evaluate("scripted", "PandaGraspCube", {"horizon": 600}, episodes=1, seed=5, workers=1)
    assert scripted["successes"] == 1 and scripted["per_episode"][0]["failure"] is None and not any(scripted["failures"].values())


def test_bad_checkpoint_is_a_clear_error(tmp_path, capsys):
    assert main([str(tmp_path / "missing.zip")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["zero", "--episodes", "2", "--workers", "0", "--json", str(tmp_path / "w.json")]) == 2
    assert "workers must be >= 1" in capsys.readouterr().err and not (tmp_path / "w.json").exists()


@pytest.mark.parametrize("argv, message", [
    (["--json", "{tmp}"], "argument --json: {tmp} is a folder, not a file"),
    (["--json", "{tmp}/afile/out.json"], "{tmp}/afile is a file, not a folder"),
    (["--trace", "{tmp}"], "argument --trace: {tmp} is a folder, not a file"),
    (["--seed", "-1"], "argument --seed: a seed is a whole number >= 0, got -1"),
])
def test_bad_arguments_are_refused_before_any_episode(tmp_path, capsys, argv, message):
    (tmp_path / "afile").write_text("")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    with pytest.raises(SystemExit) as exit_:  # argparse refuses it: nothing evaluated, nothing written
        main(["zero", "--episodes", "1", *argv])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert message.replace("{tmp}", str(tmp_path)) in err.splitlines()[-1]


@pytest.mark.parametrize("argv, message", [
    (["--env-option", "object_xy_range=[0.04"], "env option object_xy_range: '[0.04' is not a YAML value"),
    (["--perturb", "action_delay=1", "--perturb", "action_delay=3"], "perturbation action_delay is given twice"),
    (["--env-option", "=3"], "has no key before '='"),
    (["--env-option", "horizon=0"], "horizon must be a whole number of policy steps >= 1, got 0"),
    (["--env-option", "horizon=true"], "horizon must be a whole number of policy steps >= 1, got True"),
])
def test_bad_options_are_one_line_errors(capsys, argv, message):
    assert main(["zero", "--episodes", "1", "--workers", "1", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("error: ") and message in err, err


RANDOMISED = {"horizon": 40, "object_xy_range": [0.05, 0.05], "joint_noise": 0.02}


@pytest.mark.parametrize("policy", ["random", "scripted"])
def test_randomised_evaluation_depends_on_the_seeds_not_the_workers(policy):
    one = evaluate(policy, "PandaGraspCube", RANDOMISED, episodes=4, seed=3, workers=1)
    two = evaluate(policy, "PandaGraspCube", RANDOMISED, episodes=4, seed=3, workers=2)
    assert one["workers"] == 1 and two["workers"] == 2
    assert one["per_episode"] == two["per_episode"]  # every metric of every episode, exactly
    assert one["distinct_starts"] == 4 and one["distinct_episodes"] == 4
    other = evaluate(policy, "PandaGraspCube", RANDOMISED, episodes=4, seed=4, workers=1)
    assert other["per_episode"][:3] == one["per_episode"][1:]  # episode i is a function of seed + i alone
    new = other["per_episode"][3]
    assert new["start"] not in {e["start"] for e in one["per_episode"]}
    assert new["return"] not in {e["return"] for e in one["per_episode"]}


def test_random_policy_is_seeded_per_episode():
    """Its actions are a function of the episode's seed, not of how many episodes the process ran."""
    import robosuite

    from rs_panda_grasp.evaluate import run_episode
    from rs_panda_grasp.policies import RandomPolicy

    env = robosuite.make("PandaGraspCube", robots="Panda", horizon=10)
    policy = RandomPolicy()
    first = run_episode(env, policy, seed=5, trace=True)
    run_episode(env, policy, seed=6)
    again = run_episode(env, policy, seed=5, trace=True)
    fresh = run_episode(env, RandomPolicy(), seed=5, trace=True)
    other = run_episode(env, RandomPolicy(), seed=6, trace=True)
    env.close()
    for episode in (again, fresh):
        np.testing.assert_array_equal(episode["trace"]["torque"], first["trace"]["torque"])
    assert not np.array_equal(other["trace"]["torque"], first["trace"]["torque"])


def test_limit_exit_leaves_the_band_the_noise_put_the_elbow_in(make_env):
    """The floor policy: a start inside the band (2% noise, elbow on its edge at q0) is left within
    a few dozen steps, while holding still stays in it; from q0 itself nothing is ever in the band."""
    from rs_panda_grasp.evaluate import run_episode
    from rs_panda_grasp.policies import LimitExitPolicy, ZeroPolicy
    from rs_panda_grasp.rewards import joint_limit_proximity

    env = make_env("PandaGraspCube", joint_noise=0.02, horizon=80)
    in_band = []
    for seed in range(424242, 424262):
        env.rng = np.random.default_rng(seed)
        env.reset()
        q = env._mj_data.qpos[env._arm_qpos]
        if joint_limit_proximity(q, env._joint_low, env._joint_high, env.joint_limit_tolerance).any():
            in_band.append(seed)
    assert in_band, "2% joint noise should put some starts inside the elbow's band"
    seed = in_band[0]
    still = run_episode(env, ZeroPolicy(), seed)
    leave = run_episode(env, LimitExitPolicy(), seed)
    assert still["near_limit_fraction"] == 1.0
    assert 0.0 < leave["near_limit_fraction"] < 0.75
    # the start's band steps, not the policy's: neither ever brings a joint back into its band
    assert still["band_reentry_fraction"] == 0.0 and leave["band_reentry_fraction"] == 0.0
    nominal = make_env("PandaGraspCube", joint_noise=0.0, horizon=40)
    assert run_episode(nominal, LimitExitPolicy(), 0)["near_limit_fraction"] == 0.0


def test_teacher_spec_runs_the_pretraining_teacher_with_its_options():
    from rs_panda_grasp.policies import TeacherPolicy, load

    policy = load("teacher:limit_push=2.0, descend_funnel=4.0,lift_to=0.13")
    assert isinstance(policy, TeacherPolicy)
    assert policy.options == {"limit_push": 2.0, "descend_funnel": 4.0, "lift_to": 0.13}
    env = make_task("PandaGraspCube", {"joint_noise": 0.02})
    env.reset()
    policy.reset(env)
    script = policy.script
    assert script.stateless and script.lift_to == 0.13 and script.limit_push == 2.0
    np.testing.assert_allclose(script.hold_rot, nominal_hand_rotation(env))  # q0's, not the noisy start's
    env.close()
    result = evaluate("teacher:lift_to=0.13", "PandaGraspCube", {"horizon": 450}, episodes=1, seed=0, workers=1)
    assert result["success_rate"] == 1.0


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("teacher:speed=1", "unknown 'speed'"),
        ("teacher:limit_push=fast", "a number for teacher.limit_push"),
        ("teacher:limit_push", "must look like key=value"),
        ("teacher:stateless=false", "unknown 'stateless'"),  # the teacher is stateless by definition
        ("teacher:limit_push=2,limit_push=3", "teacher option 'limit_push' is given twice"),
    ],
)
def test_bad_teacher_spec_names_the_option(spec, message):
    from rs_panda_grasp.policies import load

    with pytest.raises(ValueError, match=message):
        load(spec)


def test_band_steps_split_the_starts_band_from_re_entries():
    """Joint 1 starts inside its band: its steps there are the start's until it leaves; a joint
    inside its band after having been out of it (joint 1 again, or joint 2 that started out) is a re-entry."""
    from rs_panda_grasp.evaluate import BandSteps

    flags = lambda *inside: np.array([j in inside for j in range(7)])  # noqa: E731
    band = BandSteps(flags(0))
    for step in (flags(0), flags(0), flags(), flags(0), flags(1), flags(), flags(0, 1)):
        band.add(step)
    assert (band.band, band.reentry) == (5, 3)
    late = BandSteps(flags(0))
    late.add(flags(0, 1))  # joint 2 was out at the start: in its band now is a re-entry, joint 1 still the start's
    assert (late.band, late.reentry) == (1, 1)


class _DriveJoint:
    """Drives one joint at full speed in one direction, the others held: it walks into a band from outside."""

    def __init__(self, joint: int, direction: float) -> None:
        self.joint, self.direction = joint, direction

    def reset(self, env) -> None:
        pass

    def __call__(self, obs):
        action = np.zeros(8)
        action[self.joint] = self.direction
        return action


def test_a_policy_that_drives_a_joint_into_its_band_is_counted_as_re_entering(make_env):
    from rs_panda_grasp.evaluate import run_episode, summarise

    env = make_env("PandaGraspCube", joint_noise=0.0, horizon=150)
    joint = 3  # the elbow sits 0.004 rad outside its lower band at q0
    episode = run_episode(env, _DriveJoint(joint, -1.0), seed=0)
    assert episode["near_limit_fraction_per_joint"][joint] > 0.1
    assert episode["band_reentry_fraction"] == episode["near_limit_fraction"] > 0.1  # q0 is outside every band
    summary = summarise([episode, run_episode(env, _DriveJoint(joint, +1.0), seed=0)])
    assert summary["episodes_reentering_band"] == 1
    assert summary["joint_limit_reentry_step_percent"] == pytest.approx(50.0 * episode["band_reentry_fraction"])


def test_a_mixed_scene_reports_each_episodes_object_and_the_successes_per_object():
    """On PandaGraspAnyObject each episode records the object its seed drew (checked against a reset of
    the task with that seed), and the per-object counts add up to the totals and name the misses."""
    from rs_panda_grasp.evaluate_format import format_result
    from rs_panda_grasp.gym_env import make_task
    from rs_panda_grasp.rollout import reset_episode

    options = {"horizon": 20, "object_xy_range": [0.02, 0.02]}
    result = evaluate("zero", "PandaGraspAnyObject", options, episodes=8, seed=11, workers=1)
    env = make_task("PandaGraspAnyObject", options)
    drawn = []
    for seed in range(11, 19):
        reset_episode(env, seed)
        drawn.append(env.active_family)
    env.close()
    assert [e["object"] for e in result["per_episode"]] == drawn
    assert len(set(drawn)) > 1  # 8 seeds draw more than one of the four objects
    table = result["per_object"]
    assert sorted(table) == sorted(set(drawn))
    assert {name: row["episodes"] for name, row in table.items()} == {name: drawn.count(name) for name in set(drawn)}
    assert sum(row["successes"] for row in table.values()) == result["successes"] == 0
    assert all(row["failures"]["never_grasped"] == row["episodes"] for row in table.values())
    lines = format_result(result).splitlines()
    for name, row in table.items():
        assert f"  object {name:<11} 0/{row['episodes']} = 0%, never grasped {row['episodes']}" in lines
    cube = evaluate("zero", "PandaGraspCube", options, episodes=2, seed=11, workers=1)
    assert "per_object" not in cube and "object" not in cube["per_episode"][0]  # one-object tasks: nothing added


def test_an_existing_output_file_is_overwritten_and_a_missing_folder_made(tmp_path):
    from rs_panda_grasp.files import output_problem

    (tmp_path / "old.json").write_text("{}")
    assert output_problem(tmp_path / "old.json") is None  # results are rewritten in place (atomically)
    assert output_problem(tmp_path / "new" / "deeper" / "out.json") is None  # made when written
    assert output_problem(tmp_path / "new" / "runs", folder=True) is None
    assert output_problem(tmp_path, folder=True) is None
    assert output_problem(tmp_path / "old.json", folder=True) == f"{tmp_path / 'old.json'} is a file, not a folder"
    assert output_problem(tmp_path / "old.json" / "x.json") == f"{tmp_path / 'old.json' / 'x.json'}: {tmp_path / 'old.json'} is a file, not a folder"


def test_result_files_are_refused_where_they_would_replace_a_stage_s_own_files(tmp_path, capsys):
    """An evaluation's --json once replaced a stage's eval.json, a checkpoint's metadata, even its model.zip; root's
    os.access passed /proc, so the JSON was lost after every episode ran. All refused before anything runs."""
    import shutil

    from rs_panda_grasp.evaluate import main
    from rs_panda_grasp.files import output_problem

    stage = tmp_path / "base"
    shutil.copytree(Path(__file__).resolve().parents[1] / "runs" / "recommended" / "base", stage)
    before = {p: p.read_bytes() for p in stage.rglob("*") if p.is_file()}
    for flag, target, problem in (
        ("--json", stage / "eval.json", "one of the stage's own records"),
        ("--json", stage / "final" / "checkpoint.json", "one of the stage's own records"),
        ("--json", stage / "final" / "model.zip", "must end in .json"),
        ("--json", stage / "final" / "result.json", "inside a checkpoint folder"),
        ("--trace", tmp_path / "trace.txt", "must end in .npz"),  # np.savez would have written trace.txt.npz
        ("--json", "/proc/no_such/out.json", "cannot create files in /proc"),
    ):
        with pytest.raises(SystemExit) as stop:
            main([str(stage), "--episodes", "1", "--workers", "1", flag, str(target)])
        assert stop.value.code == 2 and problem in capsys.readouterr().err
    assert {p: p.read_bytes() for p in stage.rglob("*") if p.is_file()} == before
    assert output_problem("/sys/no_such.json") is not None  # root may "access" /sys, but cannot create files there
    # beside the records, under another name, is fine; the trace's new folder is made
    assert main(["scripted", "--env", "PandaGraspCube", "--env-option", "horizon=20", "--episodes", "1", "--workers", "1",
                 "--json", str(stage / "eval_extra.json"), "--trace", str(tmp_path / "new" / "t.npz")]) == 0
    assert (stage / "eval_extra.json").is_file() and np.load(tmp_path / "new" / "t.npz")["torque"].shape[0] == 20


def test_an_unfinished_stage_says_which_checkpoint_it_evaluated(tmp_path):
    """A stage folder without final/ loads its latest checkpoints/step_N; the result and its header say which."""
    import shutil

    from rs_panda_grasp.evaluate_format import format_result

    shipped = Path(__file__).resolve().parents[1] / "runs" / "recommended" / "base"
    stage = tmp_path / "base"
    (stage / "checkpoints").mkdir(parents=True)
    shutil.copy(shipped / "stage.yaml", stage / "stage.yaml")
    shutil.copytree(shipped / "final", stage / "checkpoints" / "step_4800")
    result = evaluate(str(stage), "PandaGraspCube", {"horizon": 10}, episodes=1, workers=1)
    assert result["weights"].startswith(str(stage / "checkpoints" / "step_4800")) and "unfinished" in result["weights"]
    assert "  weights            " in format_result(result)
    assert "weights" not in evaluate(str(shipped), "PandaGraspCube", {"horizon": 10}, episodes=1, workers=1)
