"""A two-seed sweep of a tiny curriculum on a local Ray: layout, skip on rerun, aggregate, bad config."""

from __future__ import annotations

import json

import pytest
import yaml

from rs_panda_grasp.sweep import main, mean_interval

TINY = {
    "run": "sweepy",
    "defaults": {"env_options": {"horizon": 40, "object_xy_range": [0.02, 0.02]}, "n_envs": 2,
                 "ppo": {"rollout_steps": 80, "batch_size": 40, "n_epochs": 1},
                 "checkpoint_every": 80, "log_every": 80, "eval_episodes": 2},
    "stages": [{"name": "base", "timesteps": 160}, {"name": "tuned", "start_from": "base", "timesteps": 80,
                                                    "env_options": {"reward": {"joint_limits": 1.0}}}],
}


def test_two_seed_sweep_on_local_ray(tmp_path, capsys):
    config = tmp_path / "sweepy.yaml"
    config.write_text(yaml.safe_dump(TINY))
    runs = tmp_path / "runs"
    assert main([str(config), "--seeds", "0", "1", "--runs-dir", str(runs), "--cpus-per-trial", "1"]) == 0
    for seed in (0, 1):
        for stage in ("base", "tuned"):
            folder = runs / "sweepy" / f"seed_{seed}" / stage
            assert (folder / "DONE").is_file() and (folder / "final" / "model.zip").is_file()
            assert yaml.safe_load((folder / "stage.yaml").read_text())["seed"] == seed
    agg = json.loads((runs / "sweepy" / "aggregate.json").read_text())
    assert set(agg["stages"]) == {"base", "tuned"} and set(agg["stages"]["base"]["success_rate"]) == {"0", "1"}
    assert "| base |" in (runs / "sweepy" / "aggregate.md").read_text()
    capsys.readouterr()
    assert main([str(config), "--seeds", "0", "1", "--runs-dir", str(runs)]) == 0  # nothing left: Ray not even started
    out = capsys.readouterr().out
    assert "seed 0: every stage done, skipping" in out and "seed 1: every stage done, skipping" in out


def test_bad_config_is_rejected_before_ray_starts(tmp_path, capsys):
    bad = {**TINY, "defaults": {**TINY["defaults"], "n_envs": "two"}}
    config = tmp_path / "bad.yaml"
    config.write_text(yaml.safe_dump(bad))
    assert main([str(config), "--seeds", "0", "1", "--runs-dir", str(tmp_path / "runs")]) == 2
    assert "n_envs" in capsys.readouterr().err and not (tmp_path / "runs").exists()
    assert main([str(config), "--seeds", "1", "1"]) == 2
    # --stages without its start stage's final policy: refused before Ray, as the curriculum runner refuses it
    config = tmp_path / "sweepy.yaml"
    config.write_text(yaml.safe_dump(TINY))
    capsys.readouterr()
    assert main([str(config), "--seeds", "0", "--runs-dir", str(tmp_path / "runs"), "--stages", "tuned"]) == 2
    assert "stages[1].start_from: stage 'base' is not run here" in capsys.readouterr().err
    assert not (tmp_path / "runs").exists()


def test_mean_interval():
    mean, lo, hi = mean_interval([0.9, 1.0])
    assert mean == pytest.approx(0.95) and lo < 0.95 < hi == 1.0
    assert mean_interval([1.0, 1.0, 1.0])[1:] == (1.0, 1.0)
