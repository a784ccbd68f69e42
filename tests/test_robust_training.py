"""The robust-policy machinery: the four-object scene, the stateless teacher, DAgger pretraining, seeds."""

from __future__ import annotations

import json
import pickle
import shutil
from collections import Counter

import numpy as np
import pytest
import torch as th
import yaml
from dagger_interrupt import stop_after_round

from rs_panda_grasp.config import ConfigError, make_stage
from rs_panda_grasp.curriculum import main as curriculum
from rs_panda_grasp.gym_env import GraspGymEnv
from rs_panda_grasp.scripted import ScriptedGrasp, nominal_hand_rotation
from rs_panda_grasp.tasks import TASKS
from rs_panda_grasp.train import build_model, evaluate, make_vec_env


#: The scenes that hold several objects and draw one per episode (Table 1's four; the five novel ones; Table 1's
#: and three primitives).
MULTI_OBJECT_SCENES = ("PandaGraspAnyObject", "PandaGraspNovelObject", "PandaGraspPrimitives")


@pytest.mark.parametrize("scene", MULTI_OBJECT_SCENES)
def test_any_object_draws_every_family_without_rebuilding_and_points_ids_at_it(scene):
    families = TASKS[scene].families
    env = GraspGymEnv(scene, object_xy_range=[0.08, 0.08])
    model = env.env._mj_model
    seen = Counter()
    for seed in range(24):
        env.reset(seed=seed)
        e = env.env
        assert e._mj_model is model  # same compiled model: no XML re-parse
        seen[e.active_family] += 1
        body = e.sim.model.body_name2id(e.candidates[e.active_family].root_body)
        assert e._object_body == body and e._is_object.sum() >= 1
        assert np.all(model.geom_bodyid[e._is_object] == body)
        xy = e._mj_data.xpos[body][:2]
        assert np.all(np.abs(xy - np.array([0.0, -0.1])) <= 0.08 + 1e-6)
        for family, obj in e.candidates.items():  # the others wait off the table
            if family != e.active_family:
                assert e._mj_data.xpos[e.sim.model.body_name2id(obj.root_body)][0] > 1.0
    assert set(seen) == set(families)
    only = GraspGymEnv(scene, objects=[families[2]])
    for seed in range(3):
        only.reset(seed=seed)
        assert only.env.active_family == families[2]
    with pytest.raises(ValueError, match="unknown family"):
        GraspGymEnv(scene, objects=["teapot"])


def test_a_family_listed_twice_is_drawn_twice_as_often():
    """configs/recommended_blind_primitives.yaml weights its mix this way: the draw is uniform over the list."""
    env = GraspGymEnv("PandaGraspAnyObject", objects=["cube", "cube", "small_cube"])
    seen = Counter()
    for seed in range(300):
        env.reset(seed=seed)
        seen[env.env.active_family] += 1
    assert set(seen) == {"cube", "small_cube"}
    assert 0.58 < seen["cube"] / 300 < 0.75  # 2/3 expected; binomial sd 0.027


@pytest.mark.parametrize("scene", MULTI_OBJECT_SCENES)
def test_parked_objects_are_out_of_the_physics_and_each_collides_again_when_drawn(scene):
    """Parked: no contact, no motion. Drawn after being parked: rests on the table, not through it."""
    env = GraspGymEnv(scene)
    seen = set()
    for seed in range(24):
        env.reset(seed=seed)
        e, d = env.env, env.env._mj_data
        bodies = {family: e.sim.model.body_name2id(obj.root_body) for family, obj in e.candidates.items()}
        parked = [b for family, b in bodies.items() if family != e.active_family]
        held = d.xpos[parked].copy()
        start_z = d.xpos[bodies[e.active_family], 2]
        for _ in range(30):
            env.step(np.zeros(8))
            geom_bodies = e._mj_model.geom_bodyid[np.r_[d.contact.geom1[: d.ncon], d.contact.geom2[: d.ncon]]]
            assert not np.isin(geom_bodies, parked).any()
        np.testing.assert_array_equal(d.xpos[parked], held)
        assert abs(d.xpos[bodies[e.active_family], 2] - start_z) < 2e-3, e.active_family
        assert np.isin(bodies[e.active_family], geom_bodies), e.active_family  # it rests on the table by contact
        seen.add(e.active_family)
    assert seen == set(TASKS[scene].families)  # every family drawn, most of them after having been parked


@pytest.mark.parametrize("scene,family", [(scene, family) for scene in MULTI_OBJECT_SCENES for family in TASKS[scene].families])
def test_stateless_teacher_lifts_every_object_from_a_randomised_start(scene, family):
    """Every object of every scene, the novel ones too: a policy's miss on one is the policy's, not the object's."""
    env = GraspGymEnv(scene, objects=[family], object_xy_range=[0.08, 0.08], joint_noise=0.02)
    env.reset(seed=3)
    script = ScriptedGrasp(stateless=True, hold_rotation=nominal_hand_rotation(env.env))
    script.reset(env.env)
    lifted = False
    for _ in range(600):
        _, _, _, _, info = env.step(script())
        lifted |= info["success"]
    assert lifted, family


def test_stateless_stage_is_a_function_of_the_state():
    env = GraspGymEnv("PandaGraspCube")
    env.reset(seed=0)
    script = ScriptedGrasp(stateless=True)
    script.reset(env.env)
    assert script.stage_from_state(np.array([0.0, -0.1, 1.2]), np.array([0.3, -0.1, 0.83])) == "approach"
    obj = env.env._mj_data.xpos[env.env._object_body].copy()
    above = obj + np.array([0.0, 0.0, 0.08])
    assert script.stage_from_state(above, obj) == "descend"
    assert script.stage_from_state(obj + np.array([0.0, 0.0, 0.01]), obj) == "close"


def test_pretrain_clones_the_teacher_sets_statistics_and_fits_the_critic():
    stage = make_stage(
        {"env_options": {"horizon": 120, "object_xy_range": [0.02, 0.02]}, "n_envs": 2,
         "ppo": {"rollout_steps": 120, "batch_size": 60}, "policy": {"pi": [64, 64], "vf": [64, 64]},
         "pretrain": {"rounds": 2, "episodes_per_round": 3, "epochs": 30, "value_epochs": 30, "log_std": -2.0}}
    )
    from rs_panda_grasp.training.pretrain import pretrain

    venv = make_vec_env(stage)
    model, vecnorm = build_model(stage, venv)
    before = evaluate(model, vecnorm, stage.config, 2, seed=99)["mean_return"]
    result = pretrain(model, vecnorm, stage, log=lambda _: None)
    venv.close()
    assert result.env_steps == 3 * 120 + 2 * 3 * 120 and result.episodes == 6  # 3 untrained episodes, then 2 rounds
    assert result.rounds[0]["round"] == "before" and result.rounds[0]["success_rate"] == 0.0
    assert result.rounds[1]["actor"] == "script" and result.rounds[2]["actor"].startswith("policy")
    assert result.rounds[-1]["actor_loss"] < 0.2  # pre-tanh squared error: the actor follows the teacher
    assert vecnorm.obs_rms.count == 720 and np.sum(vecnorm.obs_rms.var > 1e-12) > 30  # set from the data
    assert float(model.policy.log_std.detach().mean()) == pytest.approx(-2.0)
    after = evaluate(model, vecnorm, stage.config, 2, seed=99)["mean_return"]
    assert after > before  # the cloned policy approaches the cube; the random one does not


def test_dagger_from_a_warm_start_lets_the_policy_act_and_keeps_its_statistics(tmp_path):
    """start_from + pretrain: every round is the policy's, labelled by the teacher; the
    observation statistics the policy was trained with stay; the curriculum runs it end to end."""
    cfg = {
        "run": "warm",
        "defaults": {"env_options": {"horizon": 60}, "n_envs": 2, "ppo": {"rollout_steps": 120, "batch_size": 60, "n_epochs": 1},
                     "policy": {"pi": [32, 32], "vf": [32, 32], "squash": "env"}, "checkpoint_every": 120, "log_every": 120,
                     "eval_episodes": 1, "normalize": {"update": False}},
        "stages": [
            {"name": "base", "timesteps": 120, "pretrain": {"rounds": 1, "episodes_per_round": 2, "epochs": 2}},
            {"name": "moved", "start_from": "base", "env": "PandaGraspMovingCube", "timesteps": 120,
             "pretrain": {"rounds": 2, "episodes_per_round": 2, "epochs": 2}},
        ],
    }
    path = tmp_path / "warm.yaml"
    path.write_text(yaml.safe_dump(cfg))
    runs = tmp_path / "runs"
    assert curriculum([str(path), "--runs-dir", str(runs), "--no-progress"]) == 0
    rounds = json.loads((runs / "warm" / "moved" / "pretrain.json").read_text())["rounds"]
    assert rounds[0]["actor"].startswith("warm-started policy")
    assert [r["actor"] for r in rounds[1:]] == ["policy (sampled)", "policy (sampled)"]
    assert [r["dataset"] for r in rounds[1:]] == [120, 240]  # this stage's labels only

    def stats(stage: str) -> np.ndarray:
        with open(runs / "warm" / stage / "checkpoints" / "step_0" / "vecnormalize.pkl", "rb") as fh:
            return pickle.load(fh).obs_rms.mean

    assert np.array_equal(stats("moved"), stats("base"))  # the warm policy's inputs are unchanged


def test_seed_and_stages_flags_run_one_stage_under_seed_folder(tmp_path, capsys):
    cfg = {
        "run": "seeded",
        "defaults": {"env_options": {"horizon": 40}, "n_envs": 2, "ppo": {"rollout_steps": 80, "batch_size": 40, "n_epochs": 1},
                     "checkpoint_every": 80, "log_every": 80, "eval_episodes": 1},
        "stages": [{"name": "base", "timesteps": 80}, {"name": "later", "start_from": "base", "timesteps": 80}],
    }
    path = tmp_path / "seeded.yaml"
    path.write_text(yaml.safe_dump(cfg))
    runs = tmp_path / "runs"
    assert curriculum([str(path), "--runs-dir", str(runs), "--seed", "1", "--stages", "base", "--no-progress"]) == 0
    stage = runs / "seeded" / "seed_1" / "base"
    assert (stage / "DONE").is_file() and not (runs / "seeded" / "seed_1" / "later").exists()
    assert yaml.safe_load((stage / "stage.yaml").read_text())["seed"] == 1
    capsys.readouterr()
    assert curriculum([str(path), "--runs-dir", str(runs), "--seed", "1", "--stages", "later", "--no-progress"]) == 0
    assert "[1/1] later:" in capsys.readouterr().out  # counted among the stages run, not the config's
    assert curriculum([str(path), "--runs-dir", str(runs), "--stages", "nope"]) == 2
    assert "unknown stage" in capsys.readouterr().err
    # A kept stage whose start is left out and not trained there is refused before anything runs,
    # with a hint where the same stage lies under another seed's folder.
    shutil.copytree(stage / "final", runs / "seeded" / "base" / "final")  # as if trained without --seed
    assert curriculum([str(path), "--runs-dir", str(runs), "--seed", "2", "--stages", "later", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert f"stages[1].start_from: stage 'base' is not run here (--stages) and {runs / 'seeded' / 'seed_2' / 'base'} has no final/" in err
    assert f"{runs / 'seeded' / 'base'} is the run without --seed" in err
    assert not (runs / "seeded" / "seed_2").exists()


@pytest.mark.parametrize("squash", ["env", True])
def test_ppo_ratio_stays_exact_at_saturation_only_with_squash_env(squash):
    """The root of the squashed policy's overflow: atanh of samples that rounded to +-1.

    With the mean deep in saturation (12 pre-tanh) a small change of the mean (0.02) moves the log
    ratio of a stored sample by ~z * 0.02 / std per dimension, z its distance from the mean in stds:
    z ~ N(0, 1) for the stored pre-tanh sample (squash: env), but z ~ -17 for atanh's capped
    reconstruction (squash: true), for every sample and every dimension.
    """
    import torch as th

    stage = make_stage({"env_options": {"horizon": 50}, "n_envs": 2, "ppo": {"rollout_steps": 100, "batch_size": 50},
                        "policy": {"squash": squash, "log_std_init": -1.5}})
    venv = make_vec_env(stage)
    model, _ = build_model(stage, venv)
    venv.close()
    policy = model.policy
    obs = th.zeros(256, 46)
    with th.no_grad():
        policy.action_net.bias.fill_(12.0)
        policy.action_net.weight.mul_(0.0)
        actions, _, log_prob = policy(obs)
        _, again, _ = policy.evaluate_actions(obs, actions)
        assert th.allclose(again, log_prob, atol=1e-3)  # before any update the ratio is 1 either way
        policy.action_net.bias.add_(0.02)
        _, moved, _ = policy.evaluate_actions(obs, actions)
    log_ratio = (moved - log_prob).abs()
    if squash == "env":
        assert float(log_ratio.max()) < 1.5 and float(actions.abs().max()) > 5.0  # pre-tanh samples stored
    else:
        assert float(log_ratio.min()) > 5.0 and float(actions.abs().max()) <= 1.0  # the overflow's seed


def test_showcase_writes_curve_and_video(tmp_path, capsys):
    import imageio.v3 as iio

    from rs_panda_grasp.rendering import available_backends

    cfg = {
        "run": "show",
        "defaults": {"env_options": {"horizon": 40}, "n_envs": 2, "ppo": {"rollout_steps": 80, "batch_size": 40, "n_epochs": 1},
                     "checkpoint_every": 80, "log_every": 80, "eval_episodes": 2, "policy": {"squash": "env"}},
        "stages": [{"name": "base", "timesteps": 80, "showcase": True, "pretrain": {"rounds": 1, "episodes_per_round": 2, "epochs": 1}}],
    }
    path = tmp_path / "show.yaml"
    path.write_text(yaml.safe_dump(cfg))
    assert curriculum([str(path), "--runs-dir", str(tmp_path / "runs"), "--no-progress"]) == 0
    stage = tmp_path / "runs" / "show" / "base"
    curve = iio.imread(stage / "curve.png")
    assert curve.shape[0] > 200 and curve.std() > 5
    out = capsys.readouterr().out
    assert "curve.png" in out
    if not available_backends():
        pytest.fail("no EGL/OSMesa library: install libegl1 libegl-mesa0 or libosmesa6 to render the showcase video")
    frames = iio.imread(stage / "video.mp4")
    assert frames.shape[0] == 40 // 6 + 1 + 1 and frames.std() > 10  # every 6th of 40 steps (0..36), then the last
    # a video that could not be made (no GL at the time) is made by rerunning the finished stage
    (stage / "video.mp4").unlink()
    capsys.readouterr()
    assert curriculum([str(path), "--runs-dir", str(tmp_path / "runs"), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "done, skipping" in out and "video.mp4" in out
    assert iio.imread(stage / "video.mp4").shape[0] == frames.shape[0]


def _band_steps_and_lift(env: GraspGymEnv, seed: int, **teacher) -> tuple[int, bool]:
    env.reset(seed=seed)
    script = ScriptedGrasp(stateless=True, hold_rotation=nominal_hand_rotation(env.env), **teacher)
    script.reset(env.env)
    band, lifted = 0, False
    for _ in range(600):
        _, _, _, _, info = env.step(script())
        band += int(np.any(info["joints_near_limit"]))
        lifted |= info["success"]
    return band, lifted


def test_limit_push_teacher_spends_fewer_steps_in_the_joint_limit_band_and_still_lifts():
    env = GraspGymEnv("PandaGraspCube", object_xy_range=[0.08, 0.08], joint_noise=0.02)
    plain = pushed = 0
    for seed in (0, 1, 2, 3):
        b0, lift0 = _band_steps_and_lift(env, seed)
        b1, lift1 = _band_steps_and_lift(env, seed, limit_push=2.0)
        assert lift1 or not lift0, seed  # the push never costs a lift the plain teacher makes
        plain, pushed = plain + b0, pushed + b1
    assert plain > 0, "these starts should touch the band without the push"
    assert pushed < 0.6 * plain, (plain, pushed)


def test_pretrain_teacher_options_are_checked_against_the_script():


    make_stage({"pretrain": {"rounds": 1, "teacher": {"limit_push": 2.0, "limit_clamp": False}}})
    with pytest.raises(ConfigError, match="unknown 'limit_pusj'"):
        make_stage({"pretrain": {"rounds": 1, "teacher": {"limit_pusj": 2.0}}})
    with pytest.raises(ConfigError, match="a number for teacher.gain"):
        make_stage({"pretrain": {"rounds": 1, "teacher": {"gain": "fast"}}})
    with pytest.raises(ConfigError, match="true or false for teacher.limit_clamp"):
        make_stage({"pretrain": {"rounds": 1, "teacher": {"limit_clamp": 1}}})


@pytest.mark.parametrize("squash", ["env", False, True])
def test_dagger_sampler_draws_what_sb3_draws(squash):
    """The DAgger sampler's shortcut gives SB3's samples bit for bit, from the same generator state."""
    import torch as th

    from rs_panda_grasp.training.dagger_episodes import action_sampler

    stage = make_stage({"n_envs": 1, "policy": {"pi": [32, 32], "vf": [32, 32], "squash": squash, "log_std_init": -1.0}})
    venv = make_vec_env(stage)
    model, _ = build_model(stage, venv)
    policy = model.policy
    sample = action_sampler(policy)
    obs = th.as_tensor(np.random.default_rng(0).normal(size=(20, 1, 46)))
    with th.no_grad():
        th.manual_seed(5)
        ours = [sample(o) for o in obs]
        th.manual_seed(5)
        sb3 = [policy.get_distribution(o).sample() for o in obs]
    venv.close()
    for a, b in zip(ours, sb3):
        assert a.shape == (1, 8) and th.equal(a, b)
    assert not th.equal(ours[0], ours[1])  # it does sample


def _pretrained(workers: int, squash: object = "env", mean_rounds: int = 0, **pretrain_options):
    from rs_panda_grasp.training.pretrain import pretrain

    stage = make_stage(
        {"env_options": {"horizon": 80, "object_xy_range": [0.02, 0.02]}, "n_envs": 1,
         "ppo": {"rollout_steps": 80, "batch_size": 40}, "policy": {"pi": [32, 32], "vf": [32, 32], "squash": squash},
         "pretrain": {"rounds": 2, "episodes_per_round": 5, "epochs": 3, "value_epochs": 2, "log_std": -1.0, "workers": workers,
                      "mean_rounds": mean_rounds, **pretrain_options}}
    )
    venv = make_vec_env(stage)
    model, vecnorm = build_model(stage, venv)
    result = pretrain(model, vecnorm, stage, log=lambda _: None)
    venv.close()
    weights = [p.detach().clone() for p in model.policy.parameters()]
    return result, weights, vecnorm.obs_rms.mean.copy()


def test_dagger_in_worker_processes_gives_the_same_result_for_any_worker_count():
    """Each episode samples from a generator of its own seed: 2 and 3 workers (different episodes
    per process, and after different predecessors) build the same dataset, so the same policy."""
    two, three, one = _pretrained(2), _pretrained(3), _pretrained(1)
    assert two[0].env_steps == three[0].env_steps == one[0].env_steps == 5 * 80 + 2 * 5 * 80
    assert [r["actor_loss"] for r in two[0].rounds] == [r["actor_loss"] for r in three[0].rounds]
    assert two[0].value_loss == three[0].value_loss
    assert all(th.equal(a, b) for a, b in zip(two[1], three[1]))
    np.testing.assert_array_equal(two[2], three[2])
    # round 0 (the teacher acts) is the same data as in one process; the policy's rounds are not (other draws)
    assert two[0].rounds[1]["actor_loss"] == one[0].rounds[1]["actor_loss"]
    assert two[0].rounds[2]["actor_loss"] != one[0].rounds[2]["actor_loss"]


def test_dagger_workers_refuse_the_squashed_policy_before_anything_runs(tmp_path):
    from rs_panda_grasp.training.config import load_config

    path = tmp_path / "workers.yaml"
    stage = {"name": "base", "timesteps": 100, "policy": {"squash": True}, "pretrain": {"rounds": 1, "workers": 2}}
    path.write_text(yaml.safe_dump({"run": "w", "stages": [stage]}))
    with pytest.raises(ConfigError, match=r"stages\[0\]\.pretrain\.workers: more than 1 needs policy.squash env or false"):
        load_config(path, check_envs=False)
    stage["policy"]["squash"] = "env"
    path.write_text(yaml.safe_dump({"run": "w", "stages": [stage]}))
    assert load_config(path, check_envs=False).stages[0].section("pretrain").workers == 2


def test_mean_rounds_let_the_policy_act_without_noise_in_process_and_in_workers_alike(tmp_path):
    """Round 1 acting by its mean draws nothing, so one process and two workers run the same
    episodes there (the sampled round 1 above differs between them) and end on the same weights."""
    from rs_panda_grasp.training.config import load_config

    one, two = _pretrained(1, mean_rounds=1), _pretrained(2, mean_rounds=1)
    assert [r["actor"] for r in one[0].rounds] == ["untrained policy (deterministic)", "script", "policy (mean)"]
    assert [r["actor_loss"] for r in one[0].rounds] == [r["actor_loss"] for r in two[0].rounds]
    assert all(th.equal(a, b) for a, b in zip(one[1], two[1]))
    sampled = _pretrained(1)
    assert sampled[0].rounds[2]["actor"] == "policy (sampled)" and sampled[0].rounds[2]["actor_loss"] != one[0].rounds[2]["actor_loss"]
    path = tmp_path / "mean.yaml"
    path.write_text(yaml.safe_dump({"run": "m", "stages": [{"name": "base", "timesteps": 100, "pretrain": {"rounds": 2, "mean_rounds": 3}}]}))
    with pytest.raises(ConfigError, match=r"stages\[0\]\.pretrain\.mean_rounds: more than the stage's 2 rounds"):
        load_config(path, check_envs=False)


def test_failed_starts_are_revisited_latest_first_until_one_lifts():
    from rs_panda_grasp.training.pretrain import revisit_seeds, update_failed_starts

    failed = update_failed_starts([], [10, 11, 12, 13], [True, False, True, False])
    assert failed == [11, 13]
    # 14 and 16 fail newly, 15 lifts; 13 is revisited and fails again (it moves to the end), 11 lifts (it leaves)
    failed = update_failed_starts(failed, [14, 15, 16, 13, 11], [False, True, False, False, True])
    assert failed == [14, 16, 13]
    assert revisit_seeds(failed, 2) == [13, 16] and revisit_seeds(failed, 10) == [13, 16, 14] and revisit_seeds(failed, 0) == []


def test_revisits_add_episodes_from_failed_starts_and_leave_the_fresh_episodes_as_they_were(tmp_path):
    """At horizon 80 no episode lifts, so from round 2 (round 1 is the policy's first) each round
    replays 3 of round 1's starts; rounds up to the first revisit are the same data as without."""
    from rs_panda_grasp.training.config import load_config

    plain, revisiting = _pretrained(2, rounds=3), _pretrained(2, rounds=3, revisit_failures=3)
    assert [r.get("revisits") for r in revisiting[0].rounds[1:]] == [0, 0, 3]
    assert [r["actor_loss"] for r in revisiting[0].rounds[:3]] == [r["actor_loss"] for r in plain[0].rounds[:3]]
    assert revisiting[0].rounds[3]["actor_loss"] != plain[0].rounds[3]["actor_loss"]
    assert revisiting[0].env_steps == plain[0].env_steps + 3 * 80
    assert revisiting[0].rounds[3]["dataset"] == plain[0].rounds[3]["dataset"] + 3 * 80
    path = tmp_path / "sac.yaml"
    stage = {"name": "base", "algo": "sac", "timesteps": 100, "pretrain": {"rounds": 1, "revisit_failures": 5}}
    path.write_text(yaml.safe_dump({"run": "s", "stages": [stage]}))
    with pytest.raises(ConfigError, match=r"stages\[0\]\.pretrain\.revisit_failures: PPO stages only"):
        load_config(path, check_envs=False)



def _dagger_stage(workers: int):
    return make_stage(
        {"env_options": {"horizon": 60, "object_xy_range": [0.02, 0.02]}, "n_envs": 1,
         "ppo": {"rollout_steps": 60, "batch_size": 30}, "policy": {"pi": [32, 32], "vf": [32, 32]},
         "pretrain": {"rounds": 3, "episodes_per_round": 4, "epochs": 2, "value_epochs": 2, "log_std": -1.0, "workers": workers,
                      "revisit_failures": 2}}
    )


@pytest.mark.parametrize("workers", [1, 2])
def test_dagger_interrupted_after_a_round_resumes_to_the_same_policy(tmp_path, workers):
    """Every round is saved: stopped after round 1 and called again, pretraining runs rounds 2.. only and
    ends with the policy, statistics, records and step counts of a run never stopped, to the bit."""
    from rs_panda_grasp.training.pretrain import pretrain

    def run(folder, log):
        stage = _dagger_stage(workers)
        venv = make_vec_env(stage)
        try:
            model, vecnorm = build_model(stage, venv)
            result = pretrain(model, vecnorm, stage, log=log, rounds_folder=folder)
        finally:
            venv.close()
        return result, [p.detach().clone() for p in model.policy.parameters()], vecnorm.obs_rms.mean.copy()

    whole = run(None, lambda _: None)

    folder = tmp_path / "pretrain_rounds"
    assert stop_after_round(run, folder) == ["round_1"]  # the latest round only
    lines = []
    resumed = run(folder, lines.append)
    assert lines[0] == f"  pretrain: resuming after round 1 of 3 ({folder})"
    assert [line.split(":")[0] for line in lines[1:]] == ["  pretrain round 2", "  pretrain critic"]
    assert resumed[0].env_steps == whole[0].env_steps and resumed[0].episodes == whole[0].episodes
    assert resumed[0].rounds == whole[0].rounds and resumed[0].value_loss == whole[0].value_loss
    assert all(th.equal(a, b) for a, b in zip(resumed[1], whole[1]))
    np.testing.assert_array_equal(resumed[2], whole[2])
    assert resumed[0].wall_seconds > 0


def test_a_damaged_dagger_round_is_named(tmp_path):
    from rs_panda_grasp.training.dagger_checkpoint import DaggerRoundError, load_round

    saved = tmp_path / "pretrain_rounds" / "round_0"
    saved.mkdir(parents=True)
    (saved / "progress.json").write_text("{}")
    (saved / "state.pt").write_bytes(b"not torch")
    with pytest.raises(DaggerRoundError, match=r"round_0: damaged DAgger round .* remove .*pretrain_rounds to run the rounds again"):
        load_round(tmp_path / "pretrain_rounds", None, None, np.random.default_rng(0))
    th.save({"policy": {}}, saved / "state.pt")  # readable files, but keys missing: the same one error (the CLI prints it)
    np.savez(saved / "dataset.npz", observations=np.zeros((0, 46)))
    with pytest.raises(DaggerRoundError, match="KeyError"):
        load_round(tmp_path / "pretrain_rounds", None, None, np.random.default_rng(0))
