"""The one-shot section's bookkeeping: which sibling runs it reads, and the budget it prints for each."""

from __future__ import annotations

import pathlib

import yaml

from rs_panda_grasp.report_one_shot import one_shot_runs, trained_on, training_budget
from rs_panda_grasp.report_runs import Stage, load_run


def _stage(folder: pathlib.Path, config: dict) -> None:
    folder.mkdir(parents=True)
    (folder / "stage.yaml").write_text(yaml.safe_dump(config))


def test_budget_counts_ppo_steps_and_dagger_episodes_of_every_stage(tmp_path):
    base = Stage("base", tmp_path, {"timesteps": 300000, "pretrain": {"rounds": 8, "episodes_per_round": 100}})
    tune = Stage("smoothing", tmp_path, {"timesteps": 240000.0, "pretrain": {"rounds": 4, "episodes_per_round": 100}})
    plain = Stage("plain", tmp_path, {"timesteps": 1000})
    assert training_budget([base, tune, plain]) == "3 stages, 541,000 PPO steps after 1,200 DAgger episodes"
    assert training_budget([plain]) == "1,000 PPO steps after 0 DAgger episodes"
    scene = Stage("all", tmp_path, {"env": "PandaGraspAnyObjectObstacles", "timesteps": 10,
                                     "env_options": {"object_xy_range": [0.11, 0.05], "joint_noise": 0.02,
                                                     "objects": ["cube", "cylinder"], "obstacle_probability": 0.75}})
    assert trained_on(scene) == ("`PandaGraspAnyObjectObstacles`, xy +-11 x +-5 cm, 2% joint noise, objects cube, cylinder, "
                                 "cylinders in 75% of episodes; 10 PPO steps after 0 DAgger episodes")
    assert trained_on(scene, [base, scene]).endswith("; 2 stages, 300,010 PPO steps after 800 DAgger episodes")


def test_reads_this_runs_one_shot_siblings_first_and_skips_empty_ones(tmp_path):
    for name in ("mini", "mini_one_shot", "mini_one_shot_b", "other_one_shot"):
        _stage(tmp_path / name / "all_penalties", {"timesteps": 1})
    (tmp_path / "mini_one_shot_empty").mkdir()
    assert [r.name for r in one_shot_runs(tmp_path, tmp_path / "mini")] == ["mini_one_shot", "mini_one_shot_b"]
    # a run with no one-shot of its own reads every one-shot there is
    assert [r.name for r in one_shot_runs(tmp_path, tmp_path / "lone")] == ["mini_one_shot", "mini_one_shot_b", "other_one_shot"]
    assert load_run(tmp_path / "mini_one_shot_empty").stages == []
