"""Curriculum config: schema, defaults, and every kind of bad config rejected before training."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from rs_panda_grasp.config import PPO_DEFAULTS, ConfigError, load_config, shipped_configs
from rs_panda_grasp.curriculum import main
from rs_panda_grasp.rewards import BASELINE_WEIGHTS

REPO = Path(__file__).resolve().parent.parent
GOOD = {
    "run": "t",
    "defaults": {"env_options": {"horizon": 50}, "n_envs": 2, "ppo": {"rollout_steps": 100, "batch_size": 50}},
    "stages": [
        {"name": "a", "timesteps": 200},
        {"name": "b", "start_from": "a", "timesteps": 100, "env_options": {"reward": {"joint_limits": 1.0}}},
    ],
}


def write(tmp_path: Path, config: dict | str, name: str = "c.yaml") -> Path:
    path = tmp_path / name
    path.write_text(config if isinstance(config, str) else yaml.safe_dump(config))
    return path


def with_stage(**changes) -> dict:
    """GOOD with stage 1 changed (None deletes a key)."""
    config = yaml.safe_load(yaml.safe_dump(GOOD))
    for key, value in changes.items():
        if value is None:
            config["stages"][1].pop(key, None)
        else:
            config["stages"][1][key] = value
    return config


def test_defaults_are_table4_and_merge_per_key(tmp_path):
    cur = load_config(write(tmp_path, GOOD))
    a, b = cur.stages
    assert cur.run == "t" and [s.name for s in cur.stages] == ["a", "b"]
    # The reward mapping starts from the baseline; stage b adds the penalty without losing any term.
    assert a.config["env_options"]["reward"] == BASELINE_WEIGHTS
    assert b.config["env_options"]["reward"] == {**BASELINE_WEIGHTS, "joint_limits": 1.0}
    assert b.config["env_options"]["horizon"] == 50  # from defaults, merged key by key
    assert b.start_stage == "a" and b.start_path is None
    ppo = a.config["ppo"]
    assert (ppo["learning_rate"], ppo["gamma"], ppo["gae_lambda"], ppo["clip_range"]) == (3e-4, 0.99, 0.95, 0.2)
    assert (ppo["ent_coef"], ppo["vf_coef"]) == (1e-4, 0.5)
    assert a.config["policy"]["pi"] == [64, 64] and a.config["policy"]["vf"] == [128, 128]
    assert a.config["sac"]["buffer_size"] == 100_000 and a.config["sac"]["target_entropy"] == -8.0
    assert a.n_steps() == 50  # round(100 / 2 envs)


def test_ppo_rollout_is_three_episodes_and_60_minibatch_updates():
    ppo = PPO_DEFAULTS
    for n_envs in (8, 12, 16):
        from rs_panda_grasp.config import make_stage

        stage = make_stage({"n_envs": n_envs})
        rollout = stage.n_steps() * n_envs
        assert abs(rollout - 1800) <= n_envs / 2
        assert ppo["n_epochs"] * math.ceil(rollout / ppo["batch_size"]) == 60


@pytest.mark.parametrize(
    "config, key, problem",
    [
        ({**GOOD, "stagez": []}, "stagez", "unknown key"),
        (with_stage(timestep=5), "stages[1].timestep", "unknown key"),
        (with_stage(ppo={"n_epoch": 3}), "stages[1].ppo.n_epoch", "unknown key"),
        (with_stage(timesteps="100"), "stages[1].timesteps", "expected an integer"),
        (with_stage(ppo={"learning_rate": "3e-4"}), "stages[1].ppo.learning_rate", "write it with a dot"),
        (with_stage(policy={"pi": [64, "x"]}), "stages[1].policy.pi", "list of positive integers"),
        (with_stage(env="PandaGraspTeapot"), "stages[1].env", "unknown env 'PandaGraspTeapot'"),
        (with_stage(algo="a2c"), "stages[1].algo", "one of ppo, sac"),
        (with_stage(env_options={"bogus_option": 1}), "stages[1].env_options", "bogus_option"),
        (with_stage(env_options={"reward": {"lift_sucess": 2.0}}), "stages[1].env_options", "lift_sucess"),
        (with_stage(env_options={"grasp_friction_range": [1.0, 0.1]}), "stages[1].env_options", "grasp_friction_range"),
        (with_stage(env_options={"object_mass_range": [0.5, 40.0]}), "stages[1].env_options", "object_mass_range"),
        (with_stage(start_from="b"), "stages[1].start_from", "does not come before"),
        (with_stage(start_from="nope/checkpoint"), "stages[1].start_from", "neither an earlier stage nor an existing checkpoint"),
        (with_stage(algo="sac"), "stages[1].start_from", "trained ppo, this stage uses sac"),
        (with_stage(name="a"), "stages[1].name", "duplicate stage name"),
        (with_stage(timesteps=None), "stages[1].timesteps", "missing"),
        (with_stage(policy={"mean_bound": -1.0}), "stages[1].policy.mean_bound", "a number > 0"),
        (with_stage(select="first"), "stages[1].select", "one of last, best"),
        (with_stage(scripted_start_final=1.5), "stages[1].scripted_start_final", "a probability in [0, 1]"),
        (with_stage(pretrain={"rounds": 1, "teacher": {"max_speed": -0.25}}), "stages[1].pretrain.teacher", "max_speed must be > 0"),
        (with_stage(pretrain={"rounds": 1, "teacher": {"far_speed_gain": -1.5}}), "stages[1].pretrain.teacher", "far_speed_gain must be >= 0"),
        (with_stage(env_options={"horizon": 0}), "stages[1].env_options", "horizon must be a whole number of policy steps >= 1"),
        (with_stage(env_options={"control_freq": 0}), "stages[1].env_options", "control_freq must be a positive number"),
        (with_stage(device="gpu9"), "stages[1].device", "a torch device"),
        (with_stage(ppo={"gamma": 1.5}), "stages[1].ppo.gamma", "a number in [0, 1]"),
        # a fault in defaults that a stage inherits unchanged is named as the defaults'
        ({**GOOD, "defaults": {**GOOD["defaults"], "env_options": {"horizn": 50}}}, "defaults.env_options", "'horizn'"),
        ({**GOOD, "defaults": {**GOOD["defaults"], "env_options": {"reward": {"lift_heigth": 1.0}}}}, "defaults.env_options", "lift_heigth"),
        ({**GOOD, "defaults": {**GOOD["defaults"], "env": "PandaGraspTeapot"}}, "defaults.env", "unknown env 'PandaGraspTeapot'"),
        ({**GOOD, "defaults": {**GOOD["defaults"], "env_options": {"horizon": 50, "joint_noise": 0.01}},
          "stages": [GOOD["stages"][0], {**GOOD["stages"][1], "env_options": {"joint_noise": 0.9}}]},
         "stages[1].env_options", "joint_noise must be"),
    ],
)
def test_bad_config_is_one_line_exit_2_nothing_written(tmp_path, capsys, config, key, problem):
    path = write(tmp_path, config)
    runs = tmp_path / "runs"
    assert main([str(path), "--runs-dir", str(runs), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert err.startswith(f"{path}: {key}: "), err
    assert problem in err, err
    assert not runs.exists()


def test_missing_file_and_missing_checkpoint_dir(tmp_path, capsys):
    runs = tmp_path / "runs"
    assert main([str(tmp_path / "absent.yaml"), "--runs-dir", str(runs)]) == 2
    assert capsys.readouterr().err.strip() == f"{tmp_path / 'absent.yaml'}: (file): no such config file"
    empty = tmp_path / "empty_stage"
    empty.mkdir()
    (empty / "stage.yaml").write_text("algo: ppo\n")
    assert main([str(write(tmp_path, with_stage(start_from=str(empty)))), "--runs-dir", str(runs)]) == 2
    err = capsys.readouterr().err.strip()
    assert "stages[1].start_from" in err and "no model.zip" in err
    assert not runs.exists()


def test_invalid_yaml_and_wrong_top_level_type(tmp_path):
    with pytest.raises(ConfigError, match=r"c\.yaml: \(file\): invalid YAML"):
        load_config(write(tmp_path, "stages: [\n"))
    with pytest.raises(ConfigError, match=r"stages: expected a non-empty list"):
        load_config(write(tmp_path, {"stages": {"name": "a"}}))
    # PyYAML would keep the last of two equal keys silently
    with pytest.raises(ConfigError, match=r"invalid YAML: key 'timesteps' is given twice in one mapping"):
        load_config(write(tmp_path, "stages:\n  - {name: a, timesteps: 10, timesteps: 20}\n"))
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"\xff\xfe\x00stages")
    with pytest.raises(ConfigError, match=r"binary\.yaml: \(file\): not UTF-8 text"):
        load_config(binary)
    with pytest.raises(ConfigError, match=r": \(file\): a folder, not a config file"):
        load_config(tmp_path)


def test_select_best_needs_episodes_to_score_on(tmp_path):
    config = with_stage(select="best", eval_episodes=0)
    with pytest.raises(ConfigError, match=r"stages\[1\]\.eval_episodes: select: best scores each checkpoint"):
        load_config(write(tmp_path, config))
    config["stages"][1]["selection"] = {"episodes": 5}  # its own episode count: fine
    assert load_config(write(tmp_path, config)).stages[1].config["eval_episodes"] == 0


def test_runs_dir_that_is_a_file_is_refused_before_anything_runs(tmp_path, capsys):
    (tmp_path / "afile").write_text("")
    with pytest.raises(SystemExit) as exit_:
        main([str(write(tmp_path, GOOD)), "--runs-dir", str(tmp_path / "afile"), "--check"])
    assert exit_.value.code == 2 and "argument --runs-dir: " in capsys.readouterr().err


CONFIGS = REPO / "configs"


def _name(path: Path) -> str:
    """A shipped config by its path under configs/, without .yaml: 'full', 'practical/one_shot'."""
    return path.relative_to(CONFIGS).with_suffix("").as_posix()


def test_shipped_configs_include_every_subfolder():
    names = [_name(p) for p in shipped_configs()]
    on_disk = sorted(_name(p) for p in CONFIGS.rglob("*.yaml"))
    assert sorted(names) == on_disk and len(names) == len(set(names))
    assert {"full", "quick", "smoke", "one_shot", "adapt_offset10", "adapt_offset20", "adapt_moving", "sac_base", "recommended"} <= set(names)
    assert {"practical/practical_anneal", "practical/one_shot", "practical/adapt_offset10", "table3/recommended_offset10"} <= set(names)


def test_no_argument_prints_usage_and_every_shipped_config(capsys):
    assert main([]) == 2
    out = capsys.readouterr().out
    assert out.startswith("usage: python -m rs_panda_grasp.curriculum")
    listed = [line.split()[0] for line in out.split("shipped configs:\n", 1)[1].splitlines()]
    assert listed == [f"configs/{_name(p)}.yaml" for p in shipped_configs()]
    assert "configs/practical/adapt_offset10.yaml" in listed and "configs/adapt_offset10.yaml" in listed
    assert "configs/table3/recommended_moving.yaml" in listed
    for line in out.split("shipped configs:\n", 1)[1].splitlines():
        assert len(line.split(None, 1)) == 2, f"no description: {line!r}"  # each file's first comment line


def test_shipped_configs_match_the_paper_schedule():
    configs = {_name(p): load_config(p, check_envs=False, check_checkpoints=False) for p in shipped_configs()}
    full, smoke = configs["full"], configs["smoke"]
    assert [(s.name, s.config["timesteps"], s.start_stage) for s in full.stages] == [
        ("base", 10_000_000, None),
        ("redundancy", 500_000, "base"),
        ("smoothing", 500_000, "redundancy"),
        ("obstacles", 500_000, "smoothing"),
    ]
    penalties = [{k: v for k, v in s.config["env_options"]["reward"].items() if k not in BASELINE_WEIGHTS} for s in full.stages]
    assert penalties == [{}, {"joint_limits": 1.0}, {"joint_limits": 1.0, "smoothness": 1.0}, {"joint_limits": 1.0, "smoothness": 1.0, "collision": 5.0}]
    assert full.stages[-1].config["env"] == "PandaGraspObstacles"
    # smoke.yaml is full.yaml with only the run length cut: same envs, rewards, hyperparameters.
    cut = ("timesteps", "checkpoint_every", "eval_episodes", "n_envs")
    assert [s.name for s in smoke.stages] == [s.name for s in full.stages]
    for q, f in zip(smoke.stages, full.stages):
        assert {k: v for k, v in q.config.items() if k not in cut} == {k: v for k, v in f.config.items() if k not in cut}
        assert q.config["timesteps"] <= 10_000
    one = configs["one_shot"].stages
    assert len(one) == 1 and one[0].config["timesteps"] == 11_500_000 and one[0].start_stage is None
    assert set(penalties[-1]) <= set(one[0].config["env_options"]["reward"])
    sac = configs["sac_base"].stages[0]
    assert sac.algo == "sac" and sac.config["sac"]["target_entropy"] == -8.0 and sac.config["sac"]["batch_size"] == 512
    for name, offset in (("adapt_offset10", [0.0, 0.1]), ("adapt_offset20", [0.0, 0.2])):
        stage = configs[name].stages[0]
        assert stage.config["env_options"]["object_offset"] == offset and str(stage.start_path) == "runs/full/base"
    assert configs["adapt_moving"].stages[0].config["env"] == "PandaGraspMovingCube"


def _checkpoint_starts(path: Path) -> list[str]:
    """The start_from values of a config that are checkpoint paths rather than its own earlier stages."""
    raw = yaml.safe_load(path.read_text())
    names, starts = set(), []
    for stage in raw["stages"]:
        start = stage.get("start_from", (raw.get("defaults") or {}).get("start_from"))
        if start is not None and start not in names:
            starts.append(start)
        names.add(stage["name"])
    return starts


def _produced_by_shipped_config(start: str) -> bool:
    """Whether ``runs/<run>/<stage>`` (or ``runs/<run>/seed_<k>/<stage>``, which ``--seed k`` trains)
    is a stage that one of the shipped configs trains."""
    parts = Path(start).parts
    if len(parts) == 4 and re.fullmatch(r"seed_\d+", parts[2]):
        parts = (parts[0], parts[1], parts[3])
    if len(parts) != 3 or parts[0] != "runs":
        return False
    for path in shipped_configs():
        cur = load_config(path, check_envs=False, check_checkpoints=False)
        if cur.run == parts[1] and parts[2] in [s.name for s in cur.stages]:
            return True
    return False


@pytest.mark.parametrize("path", shipped_configs(), ids=_name)
def test_every_shipped_config_loads_and_builds_its_envs(path):
    """Every shipped config, configs/practical/ and configs/table3/ included, validates as the CLI
    does and each of its distinct envs builds, resets and steps on the training path.

    Configs whose start_from names a checkpoint of another run (adapt_*: runs/full/base;
    practical/adapt_*: runs/practical_anneal/base; table3/*: runs/recommended/base or seed_1/base) are loaded
    with check_checkpoints=False, because that checkpoint exists only once the other config has
    been trained; instead the path must be a stage that a shipped config trains. Every other
    config is loaded with the checkpoint check on.
    """
    from rs_panda_grasp.train import make_env

    starts = _checkpoint_starts(path)
    for start in starts:
        assert _produced_by_shipped_config(start), f"{_name(path)}: start_from {start!r} is no shipped config's stage"
    cur = load_config(path, check_envs=True, check_checkpoints=not starts)
    assert cur.stages and all(s.config["timesteps"] > 0 for s in cur.stages)
    built = set()
    for stage in cur.stages:
        env_name, options = stage.config["env"], stage.config["env_options"]
        key = yaml.safe_dump([env_name, options])
        if key in built:
            continue
        built.add(key)
        env = make_env(env_name, options)
        try:
            obs, _ = env.reset(seed=0)
            assert obs.shape == (46,) and np.isfinite(obs).all()
            obs, reward, terminated, truncated, _ = env.step(np.zeros(8))
            assert obs.shape == (46,) and np.isfinite(obs).all() and np.isfinite(reward)
            assert not terminated and not truncated
            assert env.unwrapped.env.horizon == options.get("horizon", 600)
        finally:
            env.close()


def test_every_stage_key_has_a_doc_and_a_default_that_passes_its_check():
    """The sections (training/sections.py) hold each key's default, check and doc together."""
    from rs_panda_grasp.training.sections import SECTIONS, StageSection, defaults, docs, schema

    for section in (StageSection, *SECTIONS.values()):
        checks, default = schema(section), defaults(section)
        assert all(docs(section).values()), section.__name__
        for key, value in default.items():
            if value is not None or key != "timesteps":  # timesteps: required, no default
                assert checks[key](value) is None, f"{section.__name__}.{key} = {value!r}"


def test_a_warm_start_whose_networks_differ_is_refused_before_anything_runs(tmp_path, capsys):
    """The weights are copied as they are: other layer sizes crashed after the earlier stages trained, and
    another activation trained silently on weights made for the first."""
    shipped = Path(__file__).resolve().parents[1] / "runs" / "recommended" / "base"

    def config(stages):
        path = tmp_path / "c.yaml"
        path.write_text(yaml.safe_dump({"run": "c", "stages": stages}))
        return path

    with pytest.raises(ConfigError, match=r"stages\[1\]\.policy: pi \[32, 32\] against \[64, 64\] in stage 'a', which it starts from: a warm start copies"):
        load_config(config([{"name": "a", "timesteps": 100}, {"name": "b", "start_from": "a", "timesteps": 100, "policy": {"pi": [32, 32]}}]))
    with pytest.raises(ConfigError, match=r"stages\[0\]\.policy: pi \[64, 64\] against \[256, 256\], vf \[128, 128\] against \[256, 256\], squash True against 'env' in the checkpoint"):
        load_config(config([{"name": "b", "start_from": str(shipped), "timesteps": 100}]))
    with pytest.raises(ConfigError, match=r"activation 'tanh' against 'relu'"):
        load_config(config([{"name": "b", "start_from": str(shipped), "timesteps": 100,
                             "policy": {"pi": [256, 256], "vf": [256, 256], "activation": "tanh"}}]))
    with pytest.raises(ConfigError, match=r"squash False against True"):
        load_config(config([{"name": "a", "timesteps": 100}, {"name": "b", "start_from": "a", "timesteps": 100, "policy": {"squash": False}}]))
    # the networks alike, anything else may change (the point of a fine-tune)
    same = load_config(config([{"name": "b", "start_from": str(shipped), "timesteps": 100,
                                "policy": {"pi": [256, 256], "vf": [256, 256], "squash": "env", "log_std_init": -1.0}}]))
    assert same.stages[0].start_path is not None
    assert main([str(config([{"name": "a", "timesteps": 100}, {"name": "b", "start_from": "a", "timesteps": 100, "policy": {"pi": [32]}}])),
                 "--runs-dir", str(tmp_path / "runs")]) == 2
    assert "stages[1].policy: pi [32]" in capsys.readouterr().err and not (tmp_path / "runs").exists()


def test_a_file_where_a_stage_folder_goes_is_refused_by_check(tmp_path, capsys):
    (tmp_path / "rf").mkdir()
    (tmp_path / "rf" / "smoke").write_text("")
    assert main([str(Path(__file__).resolve().parents[1] / "configs" / "smoke.yaml"), "--check", "--runs-dir", str(tmp_path / "rf")]) == 2
    assert "stages[0]: cannot write the stage's folder: " in capsys.readouterr().err


@pytest.fixture
def cuda_devices(monkeypatch):
    """Set how many CUDA devices torch reports (0: torch.cuda.is_available() is False), whatever the machine has."""
    import torch

    def fake(count: int) -> None:
        monkeypatch.setattr(torch.cuda, "is_available", lambda: count > 0)
        monkeypatch.setattr(torch.cuda, "device_count", lambda: count)

    return fake


def test_a_cuda_device_this_machine_lacks_is_refused_at_config_check(tmp_path, cuda_devices):
    """SB3 would quietly train on the CPU while stage.yaml says cuda."""
    cuda_devices(0)
    with pytest.raises(ConfigError, match=re.escape("stages[1].device: 'cuda' is not available here "
                                                    "(torch.cuda.is_available() is False); use cpu or auto")):
        load_config(write(tmp_path, with_stage(device="cuda")))
    inherited = {**GOOD, "defaults": {**GOOD["defaults"], "device": "cuda:0"}}
    with pytest.raises(ConfigError, match=re.escape("defaults.device: 'cuda:0' is not available here")):
        load_config(write(tmp_path, inherited))
    assert [s.settings.device for s in load_config(write(tmp_path, with_stage(device="auto"))).stages] == ["cpu", "auto"]
    # where another machine trains (a sweep on a cluster), the check is left to it
    assert load_config(write(tmp_path, with_stage(device="cuda")), check_device=False).stages[1].settings.device == "cuda"


def test_a_cuda_index_past_the_machine_devices_is_refused(tmp_path, cuda_devices):
    cuda_devices(2)
    assert load_config(write(tmp_path, with_stage(device="cuda:1"))).stages[1].settings.device == "cuda:1"
    with pytest.raises(ConfigError, match=re.escape("stages[1].device: 'cuda:2' is not available here "
                                                    "(torch.cuda.device_count() is 2); use cuda:0 to cuda:1, cpu or auto")):
        load_config(write(tmp_path, with_stage(device="cuda:2")))


def test_curriculum_check_refuses_a_missing_cuda_device_with_exit_2(tmp_path, capsys, cuda_devices):
    cuda_devices(0)
    assert main([str(write(tmp_path, with_stage(device="cuda"))), "--check", "--runs-dir", str(tmp_path / "runs")]) == 2
    assert "stages[1].device: 'cuda' is not available here" in capsys.readouterr().err
    assert not (tmp_path / "runs").exists()


def test_the_other_algorithms_section_on_a_stage_is_refused(tmp_path):
    """ppo: keys on a SAC stage (or sac: on a PPO one) were silently ignored; in defaults both may stand."""
    def load(stage: dict, defaults: dict | None = None):
        path = tmp_path / "c.yaml"
        path.write_text(yaml.safe_dump({"run": "c", "defaults": defaults or {}, "stages": [{"name": "base", "timesteps": 100, **stage}]}))
        return load_config(path, check_envs=False)

    with pytest.raises(ConfigError, match=r"stages\[0\]\.ppo: a sac stage does not read it; its settings go under sac:"):
        load({"algo": "sac", "ppo": {"n_epochs": 5}})
    with pytest.raises(ConfigError, match=r"stages\[0\]\.sac: a ppo stage does not read it"):
        load({"sac": {"batch_size": 64}})
    assert load({"algo": "sac"}, defaults={"ppo": {"n_epochs": 5}, "sac": {"batch_size": 64}}).stages[0].algo == "sac"
